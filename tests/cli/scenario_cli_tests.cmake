# Command-line tests of `meander scenario` (docs/scenarios.md).
#
# Included from tests/scenario_tests.cmake, this file registers the tests. The same file is also
# the checking script the tests run (cmake -P, below): it runs the scenario, checks the exit
# code, the summary's fields and the log's records, or runs a scenario twice and compares the
# logs with the wall-clock fields ("wall": {...}, always the last key of a record) removed.
#
#   cmake -DEXE=meander -DMODE=run -DSCENARIO=<yaml> -DOUT=<dir> -DEXPECT_EXIT=<code>
#         [-DSUMMARY=<key=regex|key=regex...>] [-DLOG_REGEX=<regex|regex...>]
#         [-DSTDERR_REGEX=<regex>] -P scenario_cli_tests.cmake
#   cmake -DEXE=meander -DMODE=twice -DSCENARIO=<yaml> -DOUT=<dir> -P scenario_cli_tests.cmake

if(CMAKE_SCRIPT_MODE_FILE)
  cmake_minimum_required(VERSION 3.19)  # string(JSON)
  function(run_scenario out_dir result_var stdout_var stderr_var)
    file(REMOVE_RECURSE "${out_dir}")
    execute_process(COMMAND "${EXE}" scenario "${SCENARIO}" --out "${out_dir}"
                    RESULT_VARIABLE rc OUTPUT_VARIABLE so ERROR_VARIABLE se TIMEOUT 120)
    message(STATUS "meander scenario ${SCENARIO} --out ${out_dir}: exit ${rc}\n${so}${se}")
    set(${result_var} "${rc}" PARENT_SCOPE)
    set(${stdout_var} "${so}" PARENT_SCOPE)
    set(${stderr_var} "${se}" PARENT_SCOPE)
  endfunction()

  # The log with every record's "wall" object removed.
  function(read_log_without_wall path out_var)
    if(NOT EXISTS "${path}")
      message(FATAL_ERROR "no event log ${path}")
    endif()
    file(READ "${path}" text)
    string(REGEX REPLACE ",\"wall\":{[^}]*}" "" text "${text}")
    set(${out_var} "${text}" PARENT_SCOPE)
  endfunction()

  if(MODE STREQUAL "run")
    run_scenario("${OUT}" rc so se)
    if(NOT rc STREQUAL "${EXPECT_EXIT}")
      message(FATAL_ERROR "exit code ${rc}, expected ${EXPECT_EXIT}")
    endif()
    if(DEFINED STDERR_REGEX AND NOT se MATCHES "${STDERR_REGEX}")
      message(FATAL_ERROR "stderr does not match '${STDERR_REGEX}'")
    endif()
    # A scenario that ran writes its picture (docs/maps.md): planned and flown tracks, events.
    if(rc STREQUAL "0" OR rc STREQUAL "3")
      if(NOT EXISTS "${OUT}/scenario.svg")
        message(FATAL_ERROR "no scenario.svg in ${OUT}")
      endif()
      file(READ "${OUT}/scenario.svg" picture)
      if(NOT picture MATCHES "</svg>[ \n]*$" OR NOT picture MATCHES "flown")
        message(FATAL_ERROR "scenario.svg is not a complete picture with the flown track")
      endif()
    endif()
    if(DEFINED SUMMARY AND NOT SUMMARY STREQUAL "")
      file(READ "${OUT}/summary.json" summary)
      string(REPLACE "|" ";" checks "${SUMMARY}")
      foreach(check IN LISTS checks)
        string(FIND "${check}" "=" eq)
        string(SUBSTRING "${check}" 0 ${eq} key)
        math(EXPR from "${eq} + 1")
        string(SUBSTRING "${check}" ${from} -1 regex)
        string(JSON value ERROR_VARIABLE err GET "${summary}" ${key})
        if(err)
          message(FATAL_ERROR "summary.json has no '${key}': ${err}")
        endif()
        if(NOT value MATCHES "${regex}")
          message(FATAL_ERROR "summary.json: ${key} is '${value}', expected to match '${regex}'")
        endif()
        message(STATUS "summary ${key} = ${value} (matches ${regex})")
      endforeach()
    endif()
    if(DEFINED LOG_REGEX AND NOT LOG_REGEX STREQUAL "")
      read_log_without_wall("${OUT}/events.jsonl" log)
      string(REPLACE "|" ";" regexes "${LOG_REGEX}")
      foreach(regex IN LISTS regexes)
        if(NOT log MATCHES "${regex}")
          message(FATAL_ERROR "the event log has no record matching '${regex}'")
        endif()
      endforeach()
    endif()
  elseif(MODE STREQUAL "twice")
    foreach(i 1 2)
      run_scenario("${OUT}/run${i}" rc so se)
      if(NOT rc STREQUAL "0")
        message(FATAL_ERROR "run ${i}: exit code ${rc}")
      endif()
      read_log_without_wall("${OUT}/run${i}/events.jsonl" log${i})
      file(READ "${OUT}/run${i}/summary.json" summary${i})
      string(JSON summary${i} REMOVE "${summary${i}}" wall)
    endforeach()
    if(NOT log1 MATCHES "\"event\":\"plan\"")
      message(FATAL_ERROR "the log holds no plan: nothing to compare")
    endif()
    if(NOT log1 STREQUAL log2)
      file(WRITE "${OUT}/run1.stripped.jsonl" "${log1}")
      file(WRITE "${OUT}/run2.stripped.jsonl" "${log2}")
      message(FATAL_ERROR "the two runs' logs differ beyond their wall fields: compare "
                          "${OUT}/run1.stripped.jsonl and ${OUT}/run2.stripped.jsonl")
    endif()
    if(NOT summary1 STREQUAL summary2)
      message(FATAL_ERROR "the two runs' summaries differ beyond their wall fields")
    endif()
    string(REGEX MATCHALL "\n" lines "${log1}")
    list(LENGTH lines n)
    message(STATUS "the two logs agree on all ${n} records (wall fields aside)")
  else()
    message(FATAL_ERROR "MODE must be run or twice")
  endif()
  return()
endif()

# ------------------------------------------------------------------------------------------------
# Registration

if(NOT TARGET meander)
  return()
endif()

set(MEANDER_SCENARIO_SCRIPT ${CMAKE_CURRENT_LIST_FILE})
set(MEANDER_SCENARIOS ${PROJECT_SOURCE_DIR}/config/scenarios)
set(MEANDER_SCENARIO_OUT ${CMAKE_CURRENT_BINARY_DIR}/scenario_cli)
file(MAKE_DIRECTORY ${MEANDER_SCENARIO_OUT})

# meander_scenario_test(NAME <test> SCENARIO <yaml> EXIT <code> [SUMMARY <key=regex>...]
#                       [LOG <regex>...] [STDERR <regex>])
function(meander_scenario_test)
  cmake_parse_arguments(PARSE_ARGV 0 arg "" "NAME;SCENARIO;EXIT;STDERR" "SUMMARY;LOG")
  list(JOIN arg_SUMMARY "|" summary)
  list(JOIN arg_LOG "|" log)
  set(command ${CMAKE_COMMAND} "-DEXE=$<TARGET_FILE:meander>" -DMODE=run "-DSCENARIO=${arg_SCENARIO}"
              "-DOUT=${MEANDER_SCENARIO_OUT}/${arg_NAME}" "-DEXPECT_EXIT=${arg_EXIT}"
              "-DSUMMARY=${summary}" "-DLOG_REGEX=${log}")
  if(DEFINED arg_STDERR)
    list(APPEND command "-DSTDERR_REGEX=${arg_STDERR}")
  endif()
  add_test(NAME ${arg_NAME} COMMAND ${command} -P ${MEANDER_SCENARIO_SCRIPT})
  set_tests_properties(${arg_NAME} PROPERTIES TIMEOUT 120 LABELS "cli;scenario")
endfunction()

# --- the shipped scenarios end where they should -----------------------------------------------
meander_scenario_test(NAME cli_scenario_jet_battery_drop_ends_at_the_fallback
  SCENARIO ${MEANDER_SCENARIOS}/jet_forecast_change_fallback.yaml
  EXIT 0
  SUMMARY "outcome=^fallback$" "ended_at=^fallback$" "fallback_decisions=^1$"
          "forecasts_loaded=^2$" "arrival_time=^[0-9]" "energy_left_wh=^1[01][0-9]\\."
  LOG "\"event\":\"forecast_loaded\",\"forecast_version\":2"
      "\"event\":\"plan\",\"forecast_version\":2,\"status\":\"found\",\"to\":\"goal\""
      "\"event\":\"fallback_triggered\""
      "\"event\":\"plan\",\"forecast_version\":2,\"status\":\"found\",\"to\":\"fallback\""
      "\"event\":\"arrived\",\"at\":\"fallback\"")

meander_scenario_test(NAME cli_scenario_jet_with_enough_energy_ends_at_the_goal
  SCENARIO ${MEANDER_SCENARIOS}/jet_forecast_change_goal.yaml
  EXIT 0
  SUMMARY "outcome=^goal$" "ended_at=^goal$" "fallback_decisions=^0$" "forecasts_loaded=^2$"
          "arrival_time=^1[0-9]\\."
  LOG "\"event\":\"plan\",\"forecast_version\":2" "\"event\":\"arrived\",\"at\":\"goal\""
      # search.refine (on by default): plans are refined, the graph route's arrival beside
      "\"event\":\"plan\",[^\n]*\"refinement\":{\"status\":\"[a-z]+\",\"improved\":true,\"graph_arrival\":\\[")

meander_scenario_test(NAME cli_scenario_strong_cross_current_reports_drift_and_reaches_the_goal
  SCENARIO ${MEANDER_SCENARIOS}/cross_current_drift.yaml
  EXIT 0
  SUMMARY "outcome=^goal$" "drift_duration=^[1-9]" "energy_left_wh=^(null)?$"
  LOG "\"event\":\"drift_began\",\"position\":{\"x\":1\\.0,\"y\":0\\.0}" "\"event\":\"drift_ended\""
      "\"position_fix\",\"source\":\"simulated\",[^\n]*\"drifting\":true")

if(EXISTS ${MEANDER_SCENARIOS}/nj_shelf_hycom.yaml)
  meander_scenario_test(NAME cli_scenario_nj_shelf_geographic_ends_at_the_goal
    SCENARIO ${MEANDER_SCENARIOS}/nj_shelf_hycom.yaml
    EXIT 0
    SUMMARY "outcome=^goal$" "arrival_utc=^2024-06-0[34]T"
    LOG "\"event\":\"forecast_loaded\",\"forecast_version\":2" "\"utc\":\"2024-06-01T06:00:00Z\""
        # who made each forecast, its run and its age at the simulated time (issue 11)
        "\"forecast_version\":2,\"label\":\"copernicus run\",\"provider\":\"meander synthetic forecast\",\"run_utc\":\"2024-06-01T00:00:00Z\",\"run_age_h\":30\.0")
endif()

# --- no route, and a forecast file the runtime rejects -------------------------------------------
set(gen_dir ${MEANDER_SCENARIO_OUT}/generated)
file(MAKE_DIRECTORY ${gen_dir})
file(WRITE ${gen_dir}/no_route.yaml
     "mission: ${PROJECT_SOURCE_DIR}/tests/cli/no_route.yaml\n"
     "simulation: { step: 0.1, end_time: 50 }\ntimeline:\n  - { at: 0, forecast: mission }\n")
meander_scenario_test(NAME cli_scenario_exits_3_and_says_so_when_no_route_exists
  SCENARIO ${gen_dir}/no_route.yaml
  EXIT 3
  SUMMARY "outcome=^no_route$" "message=^no route \\(no_route\\)" "ended_at=^elsewhere$" "plans=^1$"
  LOG "\"event\":\"plan\",\"forecast_version\":1,\"status\":\"no_route\"" "\"event\":\"end\",\"outcome\":\"no_route\"")

file(WRITE ${gen_dir}/corrupt_forecast.yaml
     "mission: ${PROJECT_SOURCE_DIR}/config/examples/nj_shelf_hycom.yaml\n"
     "simulation: { step: 120, end_time: 21600 }\ntimeline:\n  - { at: 0, forecast: mission }\n"
     "  - { at: 3600, forecast: { files: [${PROJECT_SOURCE_DIR}/tests/cli/bad/corrupt.nc] }, label: corrupt run }\n")
meander_scenario_test(NAME cli_scenario_logs_a_rejected_forecast_and_keeps_the_last_good_plan
  SCENARIO ${gen_dir}/corrupt_forecast.yaml
  EXIT 0
  SUMMARY "outcome=^end_time$" "forecasts_loaded=^1$" "forecasts_rejected=^1$" "forecast_version=^1$"
  LOG "\"event\":\"forecast_rejected\",\"label\":\"corrupt run\",\"message\":\"[^\"]*corrupt\\.nc"
      "\"t\":3600\\.0,\"utc\":\"2024-06-01T07:00:00Z\",\"event\":\"plan\",\"forecast_version\":1")

# --- the same scenario twice gives the same log, wall fields aside ---------------------------------
add_test(NAME cli_scenario_runs_twice_with_identical_logs
         COMMAND ${CMAKE_COMMAND} "-DEXE=$<TARGET_FILE:meander>" -DMODE=twice
                 "-DSCENARIO=${MEANDER_SCENARIOS}/jet_forecast_change_fallback.yaml"
                 "-DOUT=${MEANDER_SCENARIO_OUT}/twice" -P ${MEANDER_SCENARIO_SCRIPT})
set_tests_properties(cli_scenario_runs_twice_with_identical_logs PROPERTIES TIMEOUT 240 LABELS "cli;scenario")

# --- bad scenario files: exit 2, naming the file and the key -----------------------------------------
# Written here rather than kept as fixtures: each differs from a good scenario in one place.
set(bad_dir ${MEANDER_SCENARIO_OUT}/bad)
file(MAKE_DIRECTORY ${bad_dir})
set(good_head "mission: ${PROJECT_SOURCE_DIR}/config/examples/jet_sp1.yaml\n")
set(good_sim "simulation: { step: 0.05, end_time: 20 }\n")
file(WRITE ${bad_dir}/unknown_key.yaml
     "${good_head}simulation: { step: 0.05, end_time: 20, sped: 3 }\ntimeline:\n  - { at: 0, forecast: mission }\n")
file(WRITE ${bad_dir}/times_not_increasing.yaml
     "${good_head}${good_sim}timeline:\n  - { at: 0, forecast: mission }\n  - { at: 4, goal: [8, 2] }\n"
     "  - { at: 4, position: simulated }\n")
file(WRITE ${bad_dir}/missing_mission_file.yaml
     "mission: { file: no_such_mission.yaml }\n${good_sim}timeline:\n  - { at: 0, forecast: mission }\n")
file(WRITE ${bad_dir}/unknown_forecast_key.yaml
     "${good_head}${good_sim}timeline:\n  - { at: 0, forecast: { kind: meandering_jet, B1: 2 } }\n")

set(meander_scenario_bad
  "unknown_key" "unknown_key\\.yaml: simulation\\.sped: unknown key .*\\(line 2\\)"
  "times_not_increasing" "times_not_increasing\\.yaml: timeline\\[2\\]\\.at: must be later than timeline\\[1\\]\\.at \\(4\\)"
  "missing_mission_file" "missing_mission_file\\.yaml: mission\\.file: cannot read the mission file 'no_such_mission\\.yaml'"
  "unknown_forecast_key" "unknown_forecast_key\\.yaml: timeline\\[0\\]\\.forecast\\.B1: not a key of field kind meandering_jet")
list(LENGTH meander_scenario_bad n)
math(EXPR last "${n} - 1")
foreach(i RANGE 0 ${last} 2)
  math(EXPR j "${i} + 1")
  list(GET meander_scenario_bad ${i} fixture)
  list(GET meander_scenario_bad ${j} regex)
  meander_scenario_test(NAME cli_scenario_exits_2_and_names_the_key_for_${fixture}
    SCENARIO ${bad_dir}/${fixture}.yaml
    EXIT 2
    STDERR "${regex}")
endforeach()
