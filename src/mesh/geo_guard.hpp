// A .geo file is a program: gmsh's language can run commands (System, SystemCall, OnelabRun),
// write, rename or delete files (Printf > file, Save, Print, CreateDir, DeleteFile, RenameFile),
// end the process (Exit, Abort), sleep, and read any file (Include, Merge, ShapeFromFile). granfv
// treats .geo files as untrusted input: before gmsh reads one, its text (with every file it
// Includes) is scanned and such commands are refused with the file, line and command; Include
// must name a literal path inside the .geo's own folder. `--trust-geo` lifts the scan.
#pragma once
#include <set>
#include <string>

namespace granfv {

struct GeoScript {
  std::set<std::string> parameters;  // DefineConstant names (and their Name "..." attributes)
};

// Scans path and its Includes; throws InputError naming the file, the line and the command.
GeoScript check_geo_script(const std::string& path);

// The process-wide choice of `--trust-geo` (default: untrusted).
void set_geo_trusted(bool trusted);
bool geo_trusted();

}  // namespace granfv
