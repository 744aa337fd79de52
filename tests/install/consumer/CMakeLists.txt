# A project outside fsidoe that uses its installed surrogates library, as a user's would: only
# find_package(fsidoe), against the installed prefix (CMAKE_PREFIX_PATH), by tests/install/install_test.sh.
cmake_minimum_required(VERSION 3.25)
project(fsidoe_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(fsidoe 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE fsidoe::surrogates)
