# The netCDF forecast reader (meander_netcdf); filled in with the forecasts issue.
