# CMakeLists.txt: a program built against an installed sdre
cmake_minimum_required(VERSION 3.20)
project(sdre_demo LANGUAGES C)

find_package(sdre CONFIG REQUIRED)

add_executable(sdre-demo main.c)
target_link_libraries(sdre-demo PRIVATE sdre::core)
