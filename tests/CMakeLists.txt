# roboemu_testing: matchers, the in-process TestServer, a fake training
# function, temp dirs, a throwaway PostgreSQL cluster and the helpers that
# run the real roboemu-server and roboemu binaries.
add_library(roboemu_testing
  testing/cli_runner.cc
  testing/fake_training.cc
  testing/postgres_cluster.cc
  testing/rpc_requests.cc
  testing/server_process.cc
  testing/svg_elements.cc
  testing/temp_dir.cc
  testing/test_server.cc
  testing/tls_files.cc
  testing/trainer_calls.cc)
target_link_libraries(roboemu_testing PUBLIC roboemu_server_lib
  roboemu_client_lib GTest::gmock)
# RunCli runs this build's roboemu (tests that call it depend on it).
target_compile_definitions(roboemu_testing PRIVATE
  ROBOEMU_CLI_PATH="$<TARGET_FILE:roboemu>")

# An integration test built from integration/FILE and roboemu_testing, when
# that file is present; ARGN (RUNS_BINARIES) goes to roboemu_add_test.
function(roboemu_add_integration_test name file)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/integration/${file})
    roboemu_add_test(${name} ${ARGN}
      SOURCES integration/${file}
      LIBS roboemu_testing)
  endif()
endfunction()

roboemu_add_integration_test(integration_server_test server_integration_test.cc
  RUNS_BINARIES)

# Replicas sharing a throwaway PostgreSQL: the queue, takeover after a
# SIGKILL, cross-replica WatchJob and StopJob, the schema-version check.
roboemu_add_integration_test(integration_scale_test scale_test.cc
  RUNS_BINARIES)

# TLS, bearer token and the listen-address rule (deploy/ relies on them).
roboemu_add_integration_test(integration_security_test security_test.cc
  RUNS_BINARIES)

# deploy/: the Dockerfile, compose file, systemd unit and Kubernetes
# manifests use only flags, ports and paths the binaries accept.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/integration/deploy_test.py)
  add_test(NAME integration_deploy_test
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/integration/deploy_test.py
      --deploy-dir ${PROJECT_SOURCE_DIR}/deploy
      --server $<TARGET_FILE:roboemu-server>
      --cli $<TARGET_FILE:roboemu>)
endif()

# Operations against the real binaries: resume after kill -9, kill -9 while
# jobs finish, bad store paths at start-up, `roboemu status`.
roboemu_add_integration_test(integration_operations_test operations_test.cc
  RUNS_BINARIES)
if(TARGET integration_operations_test)
  target_compile_definitions(integration_operations_test PRIVATE
    ROBOEMU_EXPECTED_VERSION="${PROJECT_VERSION}")
endif()

# The Python client (clients/python) against the real server. Its stubs come
# from the roboemu_python_stubs target, built by default.
if(EXISTS ${PROJECT_SOURCE_DIR}/clients/python/CMakeLists.txt)
  add_subdirectory(${PROJECT_SOURCE_DIR}/clients/python
    ${CMAKE_BINARY_DIR}/clients/python)
  add_test(NAME python_client_test
    COMMAND /usr/bin/python3
      ${PROJECT_SOURCE_DIR}/clients/python/tests/client_test.py
      --server $<TARGET_FILE:roboemu-server>
      --stubs $<TARGET_PROPERTY:roboemu_python_stubs,STUBS_DIR>)
  set_tests_properties(python_client_test PROPERTIES TIMEOUT 300
    ENVIRONMENT "TEST_TMPDIR=${ROBOEMU_TEST_TMPDIR}")
endif()

# Token roles on the gRPC and the HTTP port of one TLS server.
roboemu_add_integration_test(integration_roles_test roles_test.cc)

# The HTTP port: /metrics after known activity, event streams, JSON API.
roboemu_add_integration_test(integration_http_api_test http_api_test.cc)

# The dashboard in headless Chromium against the real server (fails, naming
# scripts/setup.sh, when chromium, chromium-driver or python3-selenium are
# missing).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/integration/dashboard_test.py)
  add_test(NAME integration_dashboard_test
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/integration/dashboard_test.py
      --server $<TARGET_FILE:roboemu-server>)
  set_tests_properties(integration_dashboard_test PROPERTIES TIMEOUT 300)
endif()
