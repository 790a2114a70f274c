"""What leaves the process: Rerun recordings and blueprints (`recording`), matplotlib figures
of any run (`plotting`) and the atomic write both use (`atomic`). Knows results, not the
solver; imported on demand (``from hydrolink.output import recording``), not by
``import hydrolink``."""
