add_subdirectory(vic)
