# Tests of the netCDF forecast reader; filled in with the forecasts issue.
