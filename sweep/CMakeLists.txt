# sweep: operability sweeps (`hils sweep`, docs/sweep.md): the spec, the grid, the folder
# contract, the local engine and one Slurm array task, the operability report.
file(GLOB SWEEP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(hils_sweep STATIC ${SWEEP_SOURCES})
target_include_directories(hils_sweep PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(hils_sweep PUBLIC hils_runner sim hils_config fmt::fmt)
