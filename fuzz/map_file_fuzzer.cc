// Fuzz target: DropD map files (slam::LoadMap, read-only use of the slam layer). Map files end in
// a CRC-32, so random bytes almost never get past the container check; the first input byte
// therefore picks the mode: even, the rest is a payload that the target wraps in a valid
// container (so the fuzzer explores the record parser and the graph validation); odd, the rest is
// written as it is (the container checks). The expected camera is the tum_ros_default preset, the
// camera of the seeds.

#include "dropd/core/camera_presets.h"
#include "dropd/slam/checksummed_file.h"
#include "dropd/slam/map_file_format.h"
#include "dropd/slam/map_serializer.h"
#include "fuzz/support/fuzz_harness.h"
#include "fuzz/support/fuzz_input_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const dropd::fuzz::FuzzInputFile input("map.dmap");
  static const dropd::PinholeCamera camera = dropd::CameraPreset("tum_ros_default");
  const std::string bytes(dropd::fuzz::AsText(data + 1, size - 1));
  dropd::fuzz::RunParser([&] {
    if (data[0] % 2 == 0) {
      dropd::slam::WriteChecksummedFile(input.path(), dropd::slam::map_file::kMagic,
                                        dropd::slam::kMapFormatVersion, bytes);
    } else {
      input.Write(bytes);
    }
    const dropd::slam::LoadedMap loaded = dropd::slam::LoadMap(input.path(), camera);
    dropd::fuzz::FuzzRequire(loaded.map != nullptr, "accepted map is null");
  });
  return 0;
}
