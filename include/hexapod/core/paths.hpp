// Where the project's data files (config/, qos/, scripts/) are, for the defaults of every tool.
#pragma once

#include <string>
#include <string_view>

namespace hexapod {

// The path of data file `rel` ("config/robot.yaml", "qos/hexapod_qos.xml"), first that exists of:
//   $HEXAPOD_DATA_DIR/rel;
//   <exe>/../share/hexapod_dds/rel, for an installed executable (<prefix>/bin/<exe>);
//   the install prefix's share/hexapod_dds/rel this library was configured with;
//   the source tree's rel (a build-tree run).
// If none exists, the source tree's path, so an error message names where it was looked for.
std::string data_path(std::string_view rel);

}  // namespace hexapod
