# Uncertainty from data (issue 13) through `meander plan`, included from tests/CMakeLists.txt
# after cli_tests.cmake (its meander_cli_expect). tests/data/write_uncertainty_data.py writes
# the forecast, its ensemble members and forecast/analysis pairs with python3-netcdf4 and numpy
# (independent of Meander's writer) next to copies of the missions in tests/cli/uncertainty/.
# Without a python3 that imports netCDF4 and numpy these tests are not registered.

if(NOT TARGET meander)
  return()
endif()
execute_process(COMMAND /usr/bin/python3 -c "import netCDF4, numpy" RESULT_VARIABLE meander_unc_rc
                OUTPUT_QUIET ERROR_QUIET)
if(NOT meander_unc_rc EQUAL 0)
  message(STATUS "tests/cli: no /usr/bin/python3 with netCDF4 and numpy; uncertainty CLI tests not registered")
  return()
endif()

set(unc_dir ${MEANDER_CLI_BINARY_DIR}/uncertainty)
file(MAKE_DIRECTORY ${unc_dir})
foreach(mission ensemble calibrated bad_no_common_time bad_member_grid)
  configure_file(${CMAKE_CURRENT_LIST_DIR}/uncertainty/${mission}.yaml ${unc_dir}/${mission}.yaml COPYONLY)
endforeach()
add_test(NAME cli_uncertainty_write_data
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/data/write_uncertainty_data.py ${unc_dir})
set_tests_properties(cli_uncertainty_write_data PROPERTIES FIXTURES_SETUP uncertainty_data LABELS cli)

meander_cli_expect(NAME cli_plan_ensemble_uncertainty
                   ARGS plan --config ${unc_dir}/ensemble.yaml --out ${unc_dir}/out_ensemble --quiet
                   EXIT 0
                   STDOUT "uncertainty +current u \\+-1, v \\+-1 \\(x forecast error\\).*uncertainty from an ensemble of 8 members \\(envelope of \\|member - forecast\\| per point\\): median half-width u 0\\.[0-9]+ m/s.*status +found"
                   CLEAN_DIR ${unc_dir}/out_ensemble
                   FILES ${unc_dir}/out_ensemble/route.json)
meander_cli_expect(NAME cli_plan_calibrated_uncertainty
                   ARGS plan --config ${unc_dir}/calibrated.yaml --out ${unc_dir}/out_calibrated --quiet
                   EXIT 0
                   STDOUT "uncertainty +current u \\+-0\\.[0-9]+, v \\+-0\\.[0-9]+ \\(absolute\\).*uncertainty calibrated from 3 pairs \\([0-9]+ samples\\): current_u 0\\.[0-9]+ m/s, current_v 0\\.[0-9]+ m/s at 95\\.0 %.*held out 2 pairs.*status +found"
                   CLEAN_DIR ${unc_dir}/out_calibrated
                   FILES ${unc_dir}/out_calibrated/route.json)
meander_cli_expect(NAME cli_plan_calibrated_pair_without_common_time
                   ARGS plan --config ${unc_dir}/bad_no_common_time.yaml --out ${unc_dir}/out_bad1 --quiet
                   EXIT 2
                   STDERR "bad_no_common_time\\.yaml: uncertainty\\.calibration\\.pairs\\[1\\]: the forecast .*pair1_forecast\\.nc and the analysis .*analysis_no_common\\.nc share no time")
meander_cli_expect(NAME cli_plan_ensemble_member_on_another_grid
                   ARGS plan --config ${unc_dir}/bad_member_grid.yaml --out ${unc_dir}/out_bad2 --quiet
                   EXIT 2
                   STDERR "bad_member_grid\\.yaml: uncertainty\\.ensemble\\.members\\[1\\]: .*member_bad_grid\\.nc is not on the forecast's grid: latitudes differ")
set_tests_properties(cli_plan_ensemble_uncertainty cli_plan_calibrated_uncertainty
                     cli_plan_calibrated_pair_without_common_time cli_plan_ensemble_member_on_another_grid
                     PROPERTIES FIXTURES_REQUIRED uncertainty_data)

# route.json carries the derived uncertainty (problem.uncertainty.derived).
add_test(NAME cli_route_json_ensemble_uncertainty
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_LIST_DIR}/check_route_uncertainty.py
                 ${unc_dir}/out_ensemble/route.json ensemble)
add_test(NAME cli_route_json_calibrated_uncertainty
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_LIST_DIR}/check_route_uncertainty.py
                 ${unc_dir}/out_calibrated/route.json calibrated)
set_tests_properties(cli_route_json_ensemble_uncertainty PROPERTIES DEPENDS cli_plan_ensemble_uncertainty
                     FIXTURES_REQUIRED uncertainty_data LABELS cli)
set_tests_properties(cli_route_json_calibrated_uncertainty PROPERTIES DEPENDS cli_plan_calibrated_uncertainty
                     FIXTURES_REQUIRED uncertainty_data LABELS cli)

# meander calibrate: the bounds and the coverage they reach, calibration and ensemble.
if(TARGET meander)
  function(meander_calibrate_expect name exit regex stream)
    list(JOIN ARGN "|" joined)
    add_test(NAME ${name}
             COMMAND ${CMAKE_COMMAND} "-DEXE=$<TARGET_FILE:meander>" "-DARGS=calibrate|${joined}"
                     "-DEXPECT_EXIT=${exit}" "-D${stream}_REGEX=${regex}" -P ${MEANDER_CLI_EXPECT})
    set_tests_properties(${name} PROPERTIES TIMEOUT 120 LABELS cli FIXTURES_REQUIRED uncertainty_data)
  endfunction()
  set(d ${unc_dir})
  meander_calibrate_expect(cli_calibrate_pairs_with_holdout 0
    "3 pairs, 35910 samples per component, coverage target  95\\.0 %.*current_u +0\\.19[0-9]+ m/s +95\\.0 % +9[45]\\.[0-9] %.*current_v +0\\.19[0-9]+ m/s +95\\.0 % +9[45]\\.[0-9] %"
    STDOUT
    --pairs ${d}/pair1_forecast.nc:${d}/pair1_analysis.nc,${d}/pair2_forecast.nc:${d}/pair2_analysis.nc,${d}/pair3_forecast.nc:${d}/pair3_analysis.nc
    --holdout ${d}/holdout1_forecast.nc:${d}/holdout1_analysis.nc,${d}/holdout2_forecast.nc:${d}/holdout2_analysis.nc
    --coverage 0.95)
  # Averaged along 15 km in 3 h the iid 0.1 m/s errors have half the spread: about 0.098 m/s.
  meander_calibrate_expect(cli_calibrate_pairs_with_a_window 0
    "3 pairs, [0-9]+ windows per component, coverage target  95\\.0 %.*conformal quantile of the error averaged along tracks of 15 km in 3 h.*current_u +0\\.(09|10)[0-9]+ m/s"
    STDOUT
    --pairs ${d}/pair1_forecast.nc:${d}/pair1_analysis.nc,${d}/pair2_forecast.nc:${d}/pair2_analysis.nc,${d}/pair3_forecast.nc:${d}/pair3_analysis.nc
    --method conformal --window-km 15 --window-h 3)
  meander_calibrate_expect(cli_calibrate_window_needs_both 2 "meander calibrate: --window-h: a window needs both" STDERR
    --pairs ${d}/pair1_forecast.nc:${d}/pair1_analysis.nc --window-km 15)
  meander_calibrate_expect(cli_calibrate_bad_method 2 "meander calibrate: --method: must be linear or conformal" STDERR
    --pairs ${d}/pair1_forecast.nc:${d}/pair1_analysis.nc --method median)
  meander_calibrate_expect(cli_calibrate_a_calibrated_mission 0
    "meander calibrate: uncertainty calibrated from 3 pairs.*current_mode: absolute, current_u: 0\\.1[89]" STDOUT
    --config ${d}/calibrated.yaml)
  meander_calibrate_expect(cli_calibrate_pairs_over_a_mission_box 0 "3 pairs, 24795 samples per component" STDOUT
    --pairs ${d}/pair1_forecast.nc:${d}/pair1_analysis.nc,${d}/pair2_forecast.nc:${d}/pair2_analysis.nc,${d}/pair3_forecast.nc:${d}/pair3_analysis.nc
    --config ${d}/ensemble.yaml)
  # 8 exchangeable members cover a ninth draw 8/9 = 88.9 % of the time.
  meander_calibrate_expect(cli_calibrate_ensemble_against_a_truth 0
    "ensemble of 8 members \\(envelope.*truth .*truth01\\.nc: 30625 samples, coverage u +8[89]\\.[0-9] %, v +8[89]\\.[0-9] %"
    STDOUT
    --forecast ${d}/forecast.nc
    --members ${d}/member01.nc,${d}/member02.nc,${d}/member03.nc,${d}/member04.nc,${d}/member05.nc,${d}/member06.nc,${d}/member07.nc,${d}/member08.nc
    --truths ${d}/truth01.nc)
  meander_calibrate_expect(cli_calibrate_pair_without_common_time 2
    "meander calibrate: --pairs\\[0\\]: the forecast .*pair1_forecast\\.nc and the analysis .*analysis_no_common\\.nc share no time"
    STDERR --pairs ${d}/pair1_forecast.nc:${d}/analysis_no_common.nc)
  meander_calibrate_expect(cli_calibrate_coverage_outside_0_1 2
    "meander calibrate: uncertainty\\.calibration\\.coverage: must lie in \\(0, 1\\) \\(got 95\\)"
    STDERR --pairs ${d}/pair1_forecast.nc:${d}/pair1_analysis.nc --coverage 95)
endif()
