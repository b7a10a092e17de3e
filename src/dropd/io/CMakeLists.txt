dropd_add_layer(io
  SOURCES
    placeholder.cc
  DEPS
    dropd::core
    opencv_imgcodecs
    opencv_videoio)
