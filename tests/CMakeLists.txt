include(GoogleTest)
add_subdirectory(host)
