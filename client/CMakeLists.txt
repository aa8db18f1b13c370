# roboemu_client_lib: the CLI's commands, one file pair each; roboemu: the
# binary (main.cc only builds the app and dispatches).
add_library(roboemu_client_lib
  algorithm_names.cc
  command_error.cc
  csv.cc
  file_io.cc
  human_units.cc
  model_flags.cc
  render_command.cc
  simulate_command.cc
  svg.cc
  # The server-backed subcommands and what they share.
  connection.cc
  curve_chart.cc
  delete_command.cc
  encoding_names.cc
  export_command.cc
  health_command.cc
  import_command.cc
  job_command.cc
  job_follower.cc
  jobs_command.cc
  json_output.cc
  log_chart.cc
  model_command.cc
  models_command.cc
  plot_command.cc
  preset_names.cc
  progress_lines.cc
  progress_throttle.cc
  query_command.cc
  resume_command.cc
  status_command.cc
  stop_command.cc
  stubs.cc
  terminal_chart.cc
  train_command.cc
  train_controller_command.cc
  evaluate_command.cc
  rollout_command.cc
  rollout_svg.cc
  controller_fetch.cc
  model_fetch.cc
  watch_command.cc
  # reproduce and sweep: batches of jobs and their reports.
  embedded_server.cc
  job_runner.cc
  local_evaluation.cc
  report_charts.cc
  reproduce_command.cc
  reproduce_controllers.cc
  reproduce_report.cc
  server_process.cc
  sweep_command.cc)
target_link_libraries(roboemu_client_lib PUBLIC roboemu_api roboemu_core roboemu_proto
  gRPC::grpc++)

add_executable(roboemu main.cc)
target_link_libraries(roboemu PRIVATE roboemu_client_lib)

roboemu_add_test(client_csv_test SOURCES csv_test.cc LIBS roboemu_client_lib)
roboemu_add_test(client_human_units_test SOURCES human_units_test.cc
  LIBS roboemu_client_lib)
roboemu_add_test(client_command_error_test SOURCES command_error_test.cc
  LIBS roboemu_client_lib)
roboemu_add_test(client_commands_test SOURCES commands_test.cc
  LIBS roboemu_client_lib)
roboemu_add_test(client_cli_test SOURCES cli_test.cc
  LIBS roboemu_client_lib roboemu_testing)
add_dependencies(client_cli_test roboemu)

# The rendered scene is well-formed XML with 34 titled beams.
add_test(NAME client_render_svg_test
  COMMAND sh -c "$<TARGET_FILE:roboemu> render --env l_shape --pose 1.5,2,0.3 --obstacle 4,2.5,1.2 -o render_svg_test.svg && /usr/bin/python3 -c \"import xml.etree.ElementTree as E; ns='{http://www.w3.org/2000/svg}'; r=E.parse('render_svg_test.svg').getroot(); assert r.tag==ns+'svg', r.tag; b=[e for e in r.iter(ns+'line') if e.get('class')=='beam']; assert len(b)==34, len(b); assert all(e.find(ns+'title') is not None and e.find(ns+'title').text.startswith('sensor ') for e in b); assert len(r.get('viewBox').split())==4\""
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# The server-backed subcommands.
roboemu_add_test(client_chart_layout_test SOURCES chart_layout_test.cc
  LIBS roboemu_client_lib roboemu_testing)
roboemu_add_test(client_job_follower_test SOURCES job_follower_test.cc
  LIBS roboemu_client_lib)
roboemu_add_test(client_terminal_chart_test SOURCES terminal_chart_test.cc
  LIBS roboemu_client_lib)
if(TARGET roboemu-server)
  roboemu_add_test(client_server_process_test SOURCES server_process_test.cc RUNS_BINARIES
    LIBS roboemu_client_lib roboemu_testing)
  roboemu_add_test(client_remote_cli_test SOURCES remote_cli_test.cc RUNS_BINARIES
    LIBS roboemu_client_lib roboemu_testing)
  roboemu_add_test(client_model_cli_test SOURCES model_cli_test.cc RUNS_BINARIES
    LIBS roboemu_client_lib roboemu_testing)
endif()

# reproduce and sweep: their pure functions, then both commands end to end.
roboemu_add_test(client_sweep_command_test SOURCES sweep_command_test.cc
  LIBS roboemu_client_lib)
roboemu_add_test(client_reproduce_report_test SOURCES reproduce_report_test.cc
  LIBS roboemu_client_lib roboemu_testing)
roboemu_add_test(client_reproduce_controllers_test
  SOURCES reproduce_controllers_test.cc LIBS roboemu_client_lib)
if(TARGET roboemu-server)
  # The real binaries, smallest settings (a few seconds).
  roboemu_add_test(client_reproduce_cli_test SOURCES reproduce_cli_test.cc RUNS_BINARIES
    LIBS roboemu_client_lib roboemu_testing)
endif()
