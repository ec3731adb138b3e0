#!/usr/bin/env python3
"""Copies a forecast file's time slices [FIRST, LAST) into a new file with python3-netcdf4 (an
independent writer): the pieces of a forecast series, as a download service delivers a run in
daily files (tests/daemon/series.sh).

usage: split_forecast_times.py IN.nc OUT.nc FIRST LAST
"""
import sys

import netCDF4


def main():
    if len(sys.argv) != 5:
        sys.exit(__doc__)
    src, dst, first, last = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
    with netCDF4.Dataset(src) as a, netCDF4.Dataset(dst, "w", format="NETCDF3_64BIT_OFFSET") as b:
        b.setncatts({k: a.getncattr(k) for k in a.ncattrs()})
        for name, dim in a.dimensions.items():
            b.createDimension(name, None if dim.isunlimited() else
                              (last - first if name == "time" else len(dim)))
        for name, var in a.variables.items():
            fill = var.getncattr("_FillValue") if "_FillValue" in var.ncattrs() else None
            v = b.createVariable(name, var.datatype, var.dimensions, fill_value=fill)
            v.setncatts({k: var.getncattr(k) for k in var.ncattrs() if k != "_FillValue"})
            var.set_auto_maskandscale(False)
            v.set_auto_maskandscale(False)
            if var.dimensions and var.dimensions[0] == "time":
                v[:] = var[first:last]
            else:
                v[:] = var[:]


if __name__ == "__main__":
    main()
