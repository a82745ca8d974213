"""Exceptions raised for bad input, each naming the file, key or row at fault."""


class DroneGoError(Exception):
    """Base class for every error DroneGo raises on bad input or failed retrieval."""


class InputDataError(DroneGoError):
    """An input file or table is missing, corrupt or does not satisfy the model."""


class DownloadError(DroneGoError):
    """A download failed after its retries; the message names the URL."""


class ConfigError(DroneGoError):
    """The workflow configuration is invalid; the message names the key path."""


class ReportError(DroneGoError):
    """A report notebook failed; the message names the notebook, the cell and the error."""
