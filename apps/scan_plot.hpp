#pragma once
/// scan.svg: the departure-time scan as a picture (`meander scan --out DIR`). Pure text output,
/// thread-safe.

#include "domain/departure_scan.hpp"
#include "domain/geo_mapping.hpp"

#include <string>

namespace meander {

/// The travel-time interval [arrival.lo - depart, arrival.hi - depart] of every departure of
/// `r` as a band (min and max lines, a dot per departure searched, refinements included) over
/// the scan window [s.window_begin, s.window_end], departures without a route as grey crosses
/// on the time axis, and the optimum (r.best) marked: a vertical line, a gold star on its
/// worst-case travel time and a label with its departure and travel-time interval.
///
/// With `geo` (and its mapping set) departures are UTC on the horizontal axis (whole-hour
/// ticks "Jun 2 06Z", hours after the window's start as a second row) and travel times in
/// hours; otherwise both are the field's own time units. `title` heads the picture (escaped).
/// Valid XML for every result, an empty curve included ("no departures searched").
std::string plot_scan_svg(const ScanResult& r, const ScanSettings& s, const GeoFrame* geo,
                          const std::string& title);

}  // namespace meander
