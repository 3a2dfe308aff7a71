add_library(fibreperm_mesh Decomposition.cpp Grid.cpp WeightedPartition.cpp)
target_link_libraries(fibreperm_mesh PUBLIC fibreperm_sys)
