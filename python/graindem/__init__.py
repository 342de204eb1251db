"""graindem's outputs in Python: sensor records (.gdsn) as numpy arrays."""
from .sensor_record import RecordError, SensorRecord, read_record

__all__ = ["RecordError", "SensorRecord", "read_record"]
