#!/usr/bin/env python3
"""Splits a forecast file into a file holding only the eastward velocity and a file holding only
the northward velocity, with python3-netcdf4 (an independent writer), as some download services
deliver them (Copernicus Marine `uo` and `vo` in two files, HYCOM `water_u` and `water_v`).
Everything else (dimensions, coordinates, `tau`, global attributes such as `bulletin_date`) is
copied into both; values are copied packed, attributes unchanged, in the input's format.

usage: split_forecast_uv.py IN.nc OUT_U.nc OUT_V.nc [U_NAME V_NAME]

U_NAME and V_NAME default to the first of water_u/uo/u and water_v/vo/v found in IN.nc.
"""
import sys

import netCDF4


def copy_without(src, dst, drop):
    with netCDF4.Dataset(src) as a, netCDF4.Dataset(dst, "w", format=a.data_model) as b:
        b.setncatts({k: a.getncattr(k) for k in a.ncattrs()})
        for name, dim in a.dimensions.items():
            b.createDimension(name, None if dim.isunlimited() else len(dim))
        for name, var in a.variables.items():
            if name == drop:
                continue
            fill = var.getncattr("_FillValue") if "_FillValue" in var.ncattrs() else None
            deflate = a.data_model == "NETCDF4" and var.ndim >= 2
            v = b.createVariable(name, var.datatype, var.dimensions, fill_value=fill,
                                 zlib=deflate, complevel=1 if deflate else None)
            v.setncatts({k: var.getncattr(k) for k in var.ncattrs() if k != "_FillValue"})
            var.set_auto_maskandscale(False)
            v.set_auto_maskandscale(False)
            if var.ndim == 0:
                v.assignValue(var.getValue())
            else:
                v[:] = var[:]


def main():
    if len(sys.argv) not in (4, 6):
        sys.exit(__doc__)
    src, out_u, out_v = sys.argv[1:4]
    with netCDF4.Dataset(src) as a:
        names = list(a.variables)
    if len(sys.argv) == 6:
        u, v = sys.argv[4], sys.argv[5]
    else:
        u = next((n for n in ("water_u", "uo", "u") if n in names), None)
        v = next((n for n in ("water_v", "vo", "v") if n in names), None)
    if u not in names or v not in names:
        sys.exit("%s: no velocity pair found (variables: %s)" % (src, ", ".join(names)))
    copy_without(src, out_u, v)
    copy_without(src, out_v, u)
    print("wrote %s (%s only) and %s (%s only)" % (out_u, u, out_v, v))


if __name__ == "__main__":
    main()
