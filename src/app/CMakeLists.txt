add_library(fibreperm_app AccuracyPreset.cpp Options.cpp Effects.cpp Output.cpp ParticleOutput.cpp SeriesOutput.cpp Scene.cpp FluidOptions.cpp
            scenes/ZoneFlow.cpp scenes/PorousSlabScene.cpp scenes/PermeabilityScene.cpp
            DemOptions.cpp BundleOptions.cpp scenes/TensionScene.cpp scenes/TensionTest.cpp scenes/CantileverScene.cpp scenes/CantileverTest.cpp
            scenes/BendingScene.cpp)
target_link_libraries(fibreperm_app PUBLIC fibreperm_couple fibreperm_io)
add_executable(fibreperm main.cpp)
target_link_libraries(fibreperm PRIVATE fibreperm_app)
set_target_properties(fibreperm PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
