include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(TARGETS gnep EXPORT gnepTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/gnep DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/include/gnep/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/gnep)
install(EXPORT gnepTargets NAMESPACE gnep:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gnep)

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/gnepConfig.cmake.in
  ${PROJECT_BINARY_DIR}/gnepConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gnep)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/gnepConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/gnepConfig.cmake ${PROJECT_BINARY_DIR}/gnepConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gnep)
