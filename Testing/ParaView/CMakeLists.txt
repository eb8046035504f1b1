# Tests of the ParaView plugin (VTKCVT_BUILD_PARAVIEW_PLUGIN), label
# "paraview": pvbatch with ParaView's own Python package on PYTHONPATH (never
# the system VTK's), under xvfb-run when there is one (the chart test then
# also renders), and the distributed example under mpirun with 2 ranks.
if (NOT VTKCVT_PVBATCH)
  message(WARNING "VTKCVT_BUILD_PARAVIEW_PLUGIN: no pvbatch found, the plugin is not tested")
  return ()
endif ()

find_program(VTKCVT_XVFB_RUN xvfb-run)
set(pv_environment "PYTHONPATH=${VTKCVT_PARAVIEW_PYTHONPATH}")
set(pv_launcher)
if (VTKCVT_XVFB_RUN)
  set(pv_launcher "${VTKCVT_XVFB_RUN}" -a -s "-screen 0 1280x1024x24")
endif ()

add_test(NAME paraview_plugin_filters
  COMMAND ${pv_launcher} "${VTKCVT_PVBATCH}" --force-offscreen-rendering
    "${CMAKE_CURRENT_SOURCE_DIR}/TestPluginFilters.py"
    "${VTKCVT_PARAVIEW_PLUGIN_FILE}" "${CMAKE_CURRENT_BINARY_DIR}/plugin-filters")
set_tests_properties(paraview_plugin_filters PROPERTIES
  ENVIRONMENT "${pv_environment}" LABELS paraview TIMEOUT 300)

if (VTKCVT_MPIEXEC)
  add_test(NAME paraview_plugin_distributed
    COMMAND "${VTKCVT_MPIEXEC}" --allow-run-as-root --oversubscribe -np 2
      "${VTKCVT_PVBATCH}" "${PROJECT_SOURCE_DIR}/Examples/ParaView/DistributedCVT.py"
      "${VTKCVT_PARAVIEW_PLUGIN_FILE}" "${CMAKE_CURRENT_BINARY_DIR}/distributed" 200)
  set_tests_properties(paraview_plugin_distributed PROPERTIES
    ENVIRONMENT "${pv_environment}" LABELS paraview TIMEOUT 300
    PROCESSORS 2)
endif ()
