# The CMake package: a downstream project built against `cmake --install` of this build.
add_test(NAME package.find_package
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(package.find_package PROPERTIES TIMEOUT 300)
