# The verbs' code as an internal library (tests/apps link it), and the thin flexid executable.
add_library(flexid_cli STATIC
  atomic_file.cc
  beam_yaml.cc
  calibration_yaml.cc
  camera_observation.cc
  cli_errors.cc
  edit_distance.cc
  interrupt.cc
  experiment_yaml.cc
  fit_yaml.cc
  option_checks.cc
  resource_limits.cc
  ruler_calibration.cc
  plate_yaml.cc
  scene_camera.cc
  structure_geometry.cc
  track_csv.cc
  track_window.cc
  verb_calibrate.cc
  calibrate_stereo.cc
  verb_fit.cc
  verb_simulate.cc
  verb_track.cc
  identify_budget.cc
  track_stereo.cc
  verb_identify.cc
  verb_synth.cc
  report/experiment_section.cc
  report/figure_damping_amplitude.cc
  report/figure_decay.cc
  report/figure_path_plane.cc
  report/figure_path_time.cc
  report/figure_pixels.cc
  report/figure_plate.cc
  report/figure_shapes.cc
  report/figure_spectrum.cc
  report/figure_stereo.cc
  report/footage_facts.cc
  report/gnuplot.cc
  report/html_text.cc
  report/numeric_csv.cc
  report/parameter_table.cc
  report/uncertainty_table.cc
  report/provenance.cc
  report/report.cc
  report/report_data.cc
  report/report_page.cc
  report/report_warnings.cc
  report/segment_marks.cc
  report/time_series.cc
  report/vega_spec.cc
  report/verb_report.cc
  shape_overlays.cc
  verb_run.cc
  verb_batch.cc
  verb_demo.cc
  uncertainty_json.cc
  warnings_json.cc
  ${CMAKE_CURRENT_BINARY_DIR}/report/chart_assets.cc
  yaml_section.cc)
target_include_directories(flexid_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(flexid_cli PUBLIC flexid::ancf flexid::identify flexid::tracker yaml-cpp
                      nlohmann_json::nlohmann_json CLI11::CLI11 PRIVATE flexid_options)

add_executable(flexid main.cc)
target_link_libraries(flexid PRIVATE flexid_cli flexid_options)
# The footage codecs are a module beside the binary (tracker/CMakeLists.txt), loaded on first use.
add_dependencies(flexid flexid_footage)
install(TARGETS flexid RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The report's charting library (Vega, Vega-Lite) from npm, inlined into the binary.
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/report/chart_assets.cc
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/report/chart_assets.cc
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/report/npm -P ${CMAKE_CURRENT_SOURCE_DIR}/report/chart_assets.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/report/chart_assets.cmake
  COMMENT "Fetching the report's charting library (npm pack vega, vega-lite)" VERBATIM)
# flexid demo finds videos/ in the source tree it was built from (or FLEXID_VIDEOS, or an install).
# The report states the version it was made by.
set_source_files_properties(report/provenance.cc PROPERTIES COMPILE_DEFINITIONS FLEXID_VERSION="${PROJECT_VERSION}")
set_source_files_properties(verb_demo.cc PROPERTIES COMPILE_DEFINITIONS FLEXID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# flexid batch runs the Snakemake workflow in workflow/: installed into share/flexid/workflow (found
# beside the binary's prefix), read from the source tree by a build tree's flexid. snakemake as found
# here is the first choice at run time (then PATH); Debian's runs on /usr/bin/python3.
find_program(FLEXID_SNAKEMAKE_PROGRAM NAMES snakemake HINTS /usr/bin DOC "snakemake for flexid batch")
if(NOT FLEXID_SNAKEMAKE_PROGRAM)
  set(FLEXID_SNAKEMAKE_PROGRAM "")
endif()
set_source_files_properties(verb_batch.cc PROPERTIES COMPILE_DEFINITIONS
  "FLEXID_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\";FLEXID_SNAKEMAKE=\"${FLEXID_SNAKEMAKE_PROGRAM}\"")
install(FILES ${PROJECT_SOURCE_DIR}/workflow/Snakefile ${PROJECT_SOURCE_DIR}/workflow/flexid_batch.py
              ${PROJECT_SOURCE_DIR}/workflow/batch_summary.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/flexid/workflow)
install(FILES ${PROJECT_SOURCE_DIR}/workflow/profile/slurm/config.yaml
        DESTINATION ${CMAKE_INSTALL_DATADIR}/flexid/workflow/profile/slurm)
