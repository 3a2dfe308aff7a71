# File formats: checkpoint/restart (the fluid and DEM state in one HDF5 file), fields,
# particles and time series in HDF5 with their XDMF indexes, small text files.
add_library(fibreperm_io Checkpoint.cpp RankZeroH5.cpp Xdmf.cpp TextFile.cpp FieldFile.cpp ParticleFile.cpp Series.cpp)
target_link_libraries(fibreperm_io PUBLIC fibreperm_fvm fibreperm_dem)
