"""What a configuration or a run means: static properties and characteristics (`static`),
the modes of any vehicle (`modes`), frequency response (`frequency_response`), random roads
(`roads`, Sec. 5.3) and ride metrics (`metrics`, ISO 2631). Built on the engine's API one
level up; the functions are re-exported there (``hl.static_properties``, ``hl.roads.psd``)."""

from . import frequency_response, metrics, modes, roads, static

__all__ = ["frequency_response", "metrics", "modes", "roads", "static"]
