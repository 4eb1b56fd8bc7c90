"""failcast: failure prediction from pseudo acoustic emission of DEM rock samples."""
