this is not a netCDF file, just text saved with the wrong name
