# The installation, and the build tree laid out like it (docs/architecture.md, "Installation"):
#   bin/                      fsidoe, fsi-solve, fsi-solve-ns2d (each finds the others beside itself)
#   share/fsidoe/web/         static/ (the dashboard), vendor/ (Plotly), report/ (`fsidoe report`'s page)
#   share/fsidoe/campaigns/   the example campaigns and schema.json
#   share/man/man1/fsidoe.1   from `fsidoe --help` by help2man
#   include/fsidoe/, lib/, lib/cmake/fsidoe/   the surrogates library for find_package(fsidoe)
# The binaries find share/fsidoe from their own path (engine/install/data_dir.hpp): the build tree's
# copies below are what they use before installation, and what is installed.
include(CMakePackageConfigHelpers)

set(FSIDOE_PLOTLY_JS "${CMAKE_SOURCE_DIR}/node_modules/plotly.js-dist-min/plotly.min.js"
    CACHE FILEPATH "Plotly's plotly.min.js, served with the dashboard (setup.sh installs it with npm)")
if(NOT EXISTS "${FSIDOE_PLOTLY_JS}")
  message(FATAL_ERROR "no Plotly at ${FSIDOE_PLOTLY_JS}: run setup.sh (its npm install fetches it), or give "
                      "-DFSIDOE_PLOTLY_JS=PATH/plotly.min.js")
endif()
get_filename_component(plotly_dir "${FSIDOE_PLOTLY_JS}" DIRECTORY)

# Each data file copied into the build tree's share/fsidoe when it changes.
set(data_files)
function(fsidoe_stage source destination)
  set(target "${FSIDOE_BUILD_DATA_DIR}/${destination}")
  add_custom_command(OUTPUT "${target}" COMMAND ${CMAKE_COMMAND} -E copy "${source}" "${target}"
                     DEPENDS "${source}" VERBATIM)
  set(data_files ${data_files} "${target}" PARENT_SCOPE)
endfunction()

file(GLOB dashboard_files CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/web/static/*")
foreach(file ${dashboard_files})
  get_filename_component(name "${file}" NAME)
  fsidoe_stage("${file}" "web/static/${name}")
endforeach()
file(GLOB report_files CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/web/report/*.html" "${CMAKE_SOURCE_DIR}/web/report/*.css"
     "${CMAKE_SOURCE_DIR}/web/report/*.js")
foreach(file ${report_files})
  get_filename_component(name "${file}" NAME)
  fsidoe_stage("${file}" "web/report/${name}")
endforeach()
fsidoe_stage("${FSIDOE_PLOTLY_JS}" "web/vendor/plotly.min.js")
if(EXISTS "${plotly_dir}/LICENSE")  # Plotly's MIT notice travels with it
  fsidoe_stage("${plotly_dir}/LICENSE" "web/vendor/plotly.LICENSE")
endif()
file(GLOB campaign_files CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/campaigns/*.json")
foreach(file ${campaign_files})
  get_filename_component(name "${file}" NAME)
  fsidoe_stage("${file}" "campaigns/${name}")
endforeach()
add_custom_target(fsidoe_data ALL DEPENDS ${data_files})
# Whatever links the parts that read the data gets it built first (the tests among them).
add_dependencies(fsidoe_web fsidoe_data)
add_dependencies(fsidoe_report fsidoe_data)

install(TARGETS fsidoe fsi-solve fsi-solve-ns2d RUNTIME DESTINATION bin)
install(DIRECTORY "${FSIDOE_BUILD_DATA_DIR}" DESTINATION share)

# The man page. help2man runs `fsidoe --help` found on PATH, so that the page says "fsidoe", not the
# build tree's path; --version-string spares it `fsidoe --version`.
find_program(HELP2MAN_EXECUTABLE help2man)
if(HELP2MAN_EXECUTABLE)
  set(man_page "${CMAKE_BINARY_DIR}/share/man/man1/fsidoe.1")
  add_custom_command(
    OUTPUT "${man_page}"
    COMMAND ${CMAKE_COMMAND} -E make_directory "${CMAKE_BINARY_DIR}/share/man/man1"
    COMMAND ${CMAKE_COMMAND} -E env --modify PATH=path_list_prepend:$<TARGET_FILE_DIR:fsidoe>
            ${HELP2MAN_EXECUTABLE} --no-info --no-discard-stderr --version-string=${PROJECT_VERSION}
            "--name=design-of-experiments campaigns over FSI simulations of flapping and plunging wings"
            --output=${man_page} fsidoe
    DEPENDS fsidoe
    VERBATIM)
  add_custom_target(fsidoe_man ALL DEPENDS "${man_page}")
  install(FILES "${man_page}" DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
else()
  message(WARNING "help2man not found: the man page fsidoe.1 is not built (setup.sh installs help2man)")
endif()

# find_package(fsidoe) -> fsidoe::surrogates, its headers under include/fsidoe (included as
# "surrogates/....hpp", as inside the project).
install(TARGETS fsidoe_surrogates EXPORT fsidoeTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
file(GLOB surrogate_headers "${CMAKE_SOURCE_DIR}/surrogates/*.hpp")
install(FILES ${surrogate_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fsidoe/surrogates)
set(config_dir "${CMAKE_INSTALL_LIBDIR}/cmake/fsidoe")
install(EXPORT fsidoeTargets NAMESPACE fsidoe:: DESTINATION "${config_dir}")
configure_package_config_file("${CMAKE_CURRENT_LIST_DIR}/fsidoeConfig.cmake.in"
                              "${CMAKE_BINARY_DIR}/fsidoeConfig.cmake" INSTALL_DESTINATION "${config_dir}")
write_basic_package_version_file("${CMAKE_BINARY_DIR}/fsidoeConfigVersion.cmake"
                                 COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_BINARY_DIR}/fsidoeConfig.cmake" "${CMAKE_BINARY_DIR}/fsidoeConfigVersion.cmake"
        DESTINATION "${config_dir}")
