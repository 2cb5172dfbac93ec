"""SphereCal: sphere-probing calibration for ABB robots, with a RAPID reference interpreter."""

from importlib.metadata import version

#: The library's version. Its one home is pyproject.toml (read here from the installed
#: metadata); SC_VERSION in rapid/scFlow.mod must stay a RAPID literal and is tested against it.
__version__ = version("spherecal")
