# roboemu_testing: matchers, the in-process TestServer, a fake training
# function, temp dirs and the helper that runs the real roboemu-server
# binary.
add_library(roboemu_testing
  testing/fake_training.cc
  testing/rpc_requests.cc
  testing/server_process.cc
  testing/temp_dir.cc
  testing/test_server.cc
  testing/trainer_calls.cc)
target_link_libraries(roboemu_testing PUBLIC roboemu_server_lib GTest::gmock)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/integration/server_integration_test.cc)
  roboemu_add_test(integration_server_test
    SOURCES integration/server_integration_test.cc
    LIBS roboemu_testing)
  target_compile_definitions(integration_server_test PRIVATE
    ROBOEMU_SERVER_BINARY="$<TARGET_FILE:roboemu-server>")
  add_dependencies(integration_server_test roboemu-server)
endif()

# TLS, bearer token and the listen-address rule (deploy/ relies on them).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/integration/security_test.cc)
  roboemu_add_test(integration_security_test
    SOURCES integration/security_test.cc
    LIBS roboemu_testing)
  target_compile_definitions(integration_security_test PRIVATE
    ROBOEMU_SERVER_BINARY="$<TARGET_FILE:roboemu-server>"
    ROBOEMU_CLI_PATH="$<TARGET_FILE:roboemu>")
  add_dependencies(integration_security_test roboemu-server roboemu)
endif()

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
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/integration/operations_test.cc)
  roboemu_add_test(integration_operations_test
    SOURCES integration/operations_test.cc
    LIBS roboemu_testing)
  target_compile_definitions(integration_operations_test PRIVATE
    ROBOEMU_SERVER_BINARY="$<TARGET_FILE:roboemu-server>"
    ROBOEMU_CLI_PATH="$<TARGET_FILE:roboemu>"
    ROBOEMU_EXPECTED_VERSION="${PROJECT_VERSION}")
  add_dependencies(integration_operations_test roboemu-server roboemu)
endif()
