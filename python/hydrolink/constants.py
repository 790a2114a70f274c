"""Physical constants the package shares (a module of its own, so that the CSV readers and
the dampers can use them without importing Config)."""

G = 9.81  #: m/s^2, standard gravity: the default of Config.gravity and the g of inputs stated in g
