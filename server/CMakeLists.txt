# roboemu_server_lib: gRPC services, job manager, stores, the HTTP dashboard.
# roboemu-server: main.
find_package(PostgreSQL REQUIRED)  # PostgreSQL::PostgreSQL (libpq)

# cpp-httplib from Debian (libcpp-httplib-dev): httplib.h and a compiled
# part built with OpenSSL, zlib and Brotli, whose defines the header must
# see too; its pkg-config file carries both.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB IMPORTED_TARGET cpp-httplib)
find_path(HTTPLIB_INCLUDE_DIR httplib.h HINTS ${HTTPLIB_INCLUDE_DIRS})
if(NOT HTTPLIB_FOUND OR NOT HTTPLIB_INCLUDE_DIR)
  message(FATAL_ERROR
    "cpp-httplib (httplib.h) not found: run scripts/setup.sh")
endif()

# server/web/ embedded as byte arrays (server/web_assets.h).
set(ROBOEMU_WEB_FILES
  index.html job.html model.html app.js jobs.js job.js model.js rollout.js
  style.css
  vendor/uplot/uPlot.iife.min.js vendor/uplot/uPlot.min.css)
set(ROBOEMU_WEB_DEPENDS ${ROBOEMU_WEB_FILES})
list(TRANSFORM ROBOEMU_WEB_DEPENDS PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/web/)
string(REPLACE ";" "," ROBOEMU_WEB_LIST "${ROBOEMU_WEB_FILES}")
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cc
  COMMAND ${CMAKE_COMMAND} -DBASE=${CMAKE_CURRENT_SOURCE_DIR}/web
    -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/web_assets.cc
    -DFILES=${ROBOEMU_WEB_LIST}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/web/embed.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/embed.cmake ${ROBOEMU_WEB_DEPENDS}
  COMMENT "Embedding server/web"
  VERBATIM)

add_library(roboemu_server_lib
  active_calls.cc
  auth.cc
  controller_queries.cc
  controller_training.cc
  curve_follower.cc
  curve_writer.cc
  default_train.cc
  emulators_service.cc
  health_service.cc
  http_api.cc
  http_server.cc
  in_memory_job_store.cc
  job_log_lines.cc
  job_manager.cc
  job_manager_options.cc
  job_store.cc
  job_store_factory.cc
  log.cc
  metrics.cc
  model_record_builder.cc
  model_registry.cc
  page_tokens.cc
  postgres_connection.cc
  postgres_job_store.cc
  postgres_job_store_sql.cc
  postgres_listener.cc
  record_views.cc
  resolved_job.cc
  roles.cc
  rpc_log_interceptor.cc
  scene_svg.cc
  server.cc
  server_flags.cc
  server_metrics.cc
  server_status.cc
  simulator_service.cc
  sqlite_job_store.cc
  sqlite_job_store_sql.cc
  sqlite_values.cc
  token_table.cc
  trainer_service.cc
  ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cc)
target_link_libraries(roboemu_server_lib PUBLIC
  roboemu_api roboemu_core roboemu_proto
  gRPC::grpc++ gRPC::grpc++_reflection protobuf::libprotobuf SQLite::SQLite3
  PostgreSQL::PostgreSQL
  absl::status absl::statusor absl::strings absl::str_format
  absl::synchronization absl::time absl::flat_hash_map
  PkgConfig::HTTPLIB)

# ServerStatus reports it.
target_compile_definitions(roboemu_server_lib PRIVATE
  ROBOEMU_VERSION="${PROJECT_VERSION}")

add_executable(roboemu-server main.cc)
target_link_libraries(roboemu-server PRIVATE roboemu_server_lib)

foreach(name auth controller_job curve_writer emulators_service health_service
    job_manager job_store_contract job_store_factory job_store_queue_contract
    log metrics
    model_record_builder page_tokens postgres_job_store record_views
    resolved_job roles server server_flags simulator_service sqlite_job_store
    trainer_service)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}_test.cc)
    roboemu_add_test(server_${name}_test SOURCES ${name}_test.cc
      LIBS roboemu_server_lib roboemu_testing)
  endif()
endforeach()
