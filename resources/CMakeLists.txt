# Installed data: the bundled phantoms and example sessions under share/needlelab, and the
# desktop integration (entry, icons, AppStream metainfo) where desktops look for them.

install(DIRECTORY ${PROJECT_SOURCE_DIR}/phantoms/ DESTINATION ${NEEDLELAB_INSTALL_DATADIR}/phantoms)
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/examples/ DESTINATION ${NEEDLELAB_INSTALL_DATADIR}/examples
        FILES_MATCHING PATTERN "*.nlsession" PATTERN "*.txt")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples/python/ DESTINATION ${NEEDLELAB_INSTALL_DATADIR}/examples/python
        FILES_MATCHING PATTERN "*.py")

if(NEEDLELAB_BUILD_GUI)
  install(FILES needlelab.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
  install(FILES io.github.needlelab.NeedleLab.metainfo.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/metainfo)
  foreach(size 16 32 48 64 128 256)
    install(FILES icons/needlelab-${size}.png
            DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/${size}x${size}/apps
            RENAME needlelab.png)
  endforeach()
  install(FILES icons/needlelab.svg DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
endif()
