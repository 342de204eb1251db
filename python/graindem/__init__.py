"""graindem's outputs in Python, as numpy arrays: sensor records (.gdsn),
checkpoints (.gdck), LAMMPS/LIGGGHTS dumps and the CSV tables; the shock
and sweep figures (graindem.figures, matplotlib) and the HDF5 export
(graindem.sensor_record.to_hdf5, h5py); the ParaView files (.vtp, .pvd)."""
from .checkpoint import Checkpoint, CheckpointError, read_checkpoint
from .dump import DumpError, Frame, last_frame, read_dump
from .sensor_record import RecordError, SensorRecord, read_record, to_hdf5
from .tables import Table, read_table
from .vtk import PolyData, VtkError, read_pvd, read_vtp

__all__ = ["Checkpoint", "CheckpointError", "read_checkpoint", "DumpError", "Frame", "last_frame", "read_dump",
           "RecordError", "SensorRecord", "read_record", "to_hdf5", "Table", "read_table", "PolyData", "VtkError",
           "read_pvd", "read_vtp"]
