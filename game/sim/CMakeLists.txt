# shroud_sim: the RTS simulation (terrain queries, units, orders, selection, the RTS camera) and the
# render scene it shows. Plain C++ and glm on top of shroud_scene (for load_gltf); no Vulkan.
add_library(shroud_sim STATIC Terrain.cpp FlowField.cpp World.cpp WorldScene.cpp WorldOrders.cpp
                              RtsCamera.cpp)
target_include_directories(shroud_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(shroud_sim PUBLIC shroud_scene PRIVATE shroud_warnings)
