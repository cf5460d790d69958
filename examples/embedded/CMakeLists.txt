# The embedded example: built from the installed package, links hjtab::runtime only.
cmake_minimum_required(VERSION 3.20)
project(hjtab_embedded_example C)
find_package(hjtab CONFIG REQUIRED)
add_executable(embedded_asmpc main.c)
target_link_libraries(embedded_asmpc PRIVATE hjtab::runtime m)
