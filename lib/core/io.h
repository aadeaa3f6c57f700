// File I/O shared by every module: whole-file reads, atomic writes, output sets that appear all
// at once or not at all, PGM/PNG encoding of grids, and ROS map_server maps (PGM + YAML). One
// header, one source per job: io.cpp (hashes, reading, temporary names), writer.cpp (the writer
// rule, OutputSet, WriterLock), image_io.cpp, map_server_io.cpp and csv.cpp.
#pragma once

#include <map>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/grid2d.h"

namespace imaginav {

using Bytes = std::vector<unsigned char>;

// FNV-1a 64-bit hash of bytes (checksums, configuration hashes), and as 16 hex digits.
std::uint64_t Fnv1a64(const char* p, size_t n, std::uint64_t h = 1469598103934665603ULL);
std::string HashHex(const std::string& data);
// Standard base64 (RFC 4648, with '=' padding), for data: URIs.
std::string Base64(const std::string& data);

// Reads a whole file; throws IoError naming the file when it is missing or unreadable.
std::string ReadFile(const std::string& path);
// The last non-empty line of a file (a program's error report), trailing blanks cut; "" when
// the file is missing or empty.
std::string LastLineOf(const std::string& path);
// The largest file ReadFile reads (datasets included) [bytes].
constexpr unsigned long long kMaxInputBytes = 4ULL << 30;

// The writer rule, kept here for every tool. The loaders note each file a tool reads as its
// input (the map and catalog, the model and its metadata, the dataset, the --config file, the
// experiment file, the record); every writer then calls CheckWriteTarget on each path before
// it writes there, and refuses (ValidationError naming `field` and the path):
//   - a path that exists and is not a regular file: a FIFO, a device node, a socket, a folder,
//     a symbolic link (to anything): a tool never replaces what is not a plain file;
//   - a file that is one of the tool's inputs, by file identity (device and inode), so a hard
//     link or another spelling of the same file is caught as well.
// A path that does not exist passes.
// The rule holds in a tool's process: RunTool (bin/tool.h) turns it on first thing with
// GuardInputs. Before that (a library used in-process, the unit tests) nothing is noted.
void GuardInputs();
void NoteInput(const std::string& path);
// ReadFile, then NoteInput.
std::string ReadInput(const std::string& path);
// Takes a noted input back: a file that the tool updates in place by design (the model of
// imaginav-train --calibrate-only), just before it writes it.
void ForgetInput(const std::string& path);
void CheckWriteTarget(const std::string& path, const std::string& field = "--out");
// The noted inputs that lie under `dir` (through real paths), for a tool that is about to
// delete or replace a folder's contents.
std::vector<std::string> InputsUnder(const std::string& dir);
// Throws ValidationError naming `field` and the folder when `dir` belongs to another tool than
// `tool`: its run.yaml, or else its writer list (WriterLock), names another. A folder that holds
// neither is anybody's.
void CheckFolderOwner(const std::string& dir, const std::string& tool,
                      const std::string& field = "--out");
// The tool named by the first `tool:` line of a run.yaml text ("" when none).
std::string RunYamlTool(const std::string& text);

// Writes data to a temporary name beside path, then renames it into place, so that a reader
// never sees a partial file. Checks `path` by CheckWriteTarget first. Throws IoError.
void WriteFileAtomic(const std::string& path, const std::string& data,
                     const std::string& field = "--out");
// A temporary name beside `path` (hidden, with the host, the process and a random part), for a
// file renamed into place when complete. `keep_extension` keeps the file's extension last
// (".m.tmp~<host>~<pid>~<hex>.pt"), for files whose companions are named after them.
std::string TempName(const std::string& path, bool keep_extension = false);
// `target` relative to the folder `from_dir`, both through their real folders (symlinks
// resolved), as a map file names its catalog: a map written through a symlinked folder finds it
// by whichever path it is loaded (the map loader resolves from the real folder too).
std::string RelativePath(const std::string& target, const std::string& from_dir);

// Temporaries are hidden siblings named ".<name>.tmp~<host>~<pid>~<8 hex digits>" (or with the
// extension kept last, ".<stem>.tmp~<host>~<pid>~<8 hex digits><.ext>"), so that
// several processes, also on several hosts sharing a network file system, can write into one
// folder. A stale one is a temporary of this host whose writing process is gone;
// RemoveStaleTemporaries deletes exactly those in `dir` (not recursive; a temporary folder with
// what it holds) and leaves every other
// file: a live process's temporaries and every other host's.
bool IsStaleTemporary(const std::string& filename);
// This host's name as temporaries carry it.
std::string HostName();
void RemoveStaleTemporaries(const std::string& dir);

// A set of files for one output folder, built in memory and committed together: every file is
// first written under a temporary name, then all are renamed. If anything fails, the temporaries
// are removed and no file of the set is left behind. A set of several files is renamed under a
// marker, <dir>/INCOMPLETE, written before the first rename and removed after the last: a
// process killed between the renames leaves it, and readers (imaginav-compare) refuse such a
// folder until a rerun commits the set again. The environment variable
// IMAGINAV_TEST_KILL_AFTER_RENAMES=k makes the process SIGKILL itself after k renames (tests).
class OutputSet {
 public:
  explicit OutputSet(std::string dir) : dir_(std::move(dir)) {}
  ~OutputSet();
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;
  void Add(const std::string& name, std::string data);
  void Add(const std::string& name, const Bytes& data);
  // A file of the set that the caller streams itself (too large to hold in memory): it writes
  // TempFor(name), then adds it here; Commit renames it with the rest, and a set that is never
  // committed removes it.
  std::string TempFor(const std::string& name) const;
  void AddWritten(const std::string& name, const std::string& temp_path);
  // The content of a file added in memory (Add); null for a streamed one or one not in the set.
  const std::string* Get(const std::string& name) const {
    const auto it = files_.find(name);
    return it == files_.end() ? nullptr : &it->second;
  }
  bool Has(const std::string& name) const {
    return files_.count(name) > 0 || written_.count(name) > 0;
  }
  // Creates the folder when needed and writes every file. Throws IoError naming the folder.
  // Every target passes CheckWriteTarget before anything is written, and a run.yaml of the set
  // replaces only a run.yaml of the same tool: a folder whose run.yaml (or whose writer list,
  // see WriterLock) another tool wrote is that tool's, and is refused.
  void Commit() const;
  // The flag named in the errors of Commit's checks ("--out" unless set).
  void set_field(std::string field) { field_ = std::move(field); }
  // Makes `field` the flag of the errors and checks the set's files now against `inputs` ("" is
  // skipped) and by CheckWriteTarget: throws ValidationError naming `field` and the input when
  // a file would replace one of them (the same file under any name).
  void RefuseOverwriting(const std::vector<std::string>& inputs, const std::string& field);
  const std::string& dir() const { return dir_; }
  std::vector<std::string> Names() const;  // the files of the set, relative to dir()
  // After Commit: removes the files among `outputs` (names a tool writes into the folder) that
  // this set did not write, so that no earlier run's output stays beside this run's
  // (imaginav-navigate's profile.csv of a run with --profile, for one).
  void RemoveOtherOutputs(const std::vector<std::string>& outputs) const;

 private:
  std::string dir_;
  std::string field_ = "--out";
  std::map<std::string, std::string> files_;
  std::map<std::string, std::string> written_;  // name -> the caller's temporary
  mutable bool committed_ = false;
};

// The folder a tool writes a whole set into (imaginav-generate, -export, -import, -model
// export and import, -navigate), held while the tool runs; taking it removes the stale
// temporaries a killed writer left there (RemoveStaleTemporaries): DIR/.imaginav-written is
// flock()ed exclusively, so a second writer into the same folder is refused (exit 2) instead of
// racing it (two generate runs used to both exit 0 with one set left). The file lists what the
// tool's last run wrote there ("# imaginav-TOOL", then one name per line); Replace removes exactly
// those of them the new set lacks, and nothing a user put beside them.
class WriterLock {
 public:
  // Creates `dir` when needed. Throws ValidationError naming the folder when another writer holds
  // it, IoError when the lock cannot be made. Without Replace (a tool that failed, or one that
  // keeps no list) it leaves nothing it created: the list file, the folder if it is empty.
  WriterLock(const std::string& dir, const std::string& tool);
  ~WriterLock();
  WriterLock(const WriterLock&) = delete;
  WriterLock& operator=(const WriterLock&) = delete;
  // What the last run of the same tool wrote into the folder (empty when none, or another tool's).
  const std::vector<std::string>& written() const { return written_; }
  // After out.Commit(): removes the files of written() that `out` does not hold and records
  // `out`'s files as what this tool wrote.
  void Replace(const OutputSet& out);

 private:
  std::string dir_, tool_;
  int fd_ = -1;
  std::vector<std::string> written_;
  bool created_dir_ = false, created_file_ = false, replaced_ = false;
};

// The marker of a set being renamed into place (see OutputSet).
extern const char* const kIncompleteMarker;
// Throws ValidationError naming the folder when it holds the marker of an interrupted commit.
void RequireCommitted(const std::string& dir);

// Throws IoError unless dir exists (or can be created) and is writable. Creates nothing that
// stays behind when the folder already exists.
void CheckOutputDir(const std::string& dir);

// Grid <-> image. Row 0 of the image is the top of the grid (largest y).
cv::Mat GridToImage(const Grid8& grid);
Grid8 ImageToGrid(const cv::Mat& image, double resolution, const Point2& origin);

// Encodes an 8-bit grid as binary PGM (P5). A mask (0/1) is scaled to 0/255 with `scale_mask`.
Bytes EncodePgm(const Grid8& grid, bool scale_mask = false);
Bytes EncodePng(const cv::Mat& image);
// Decodes a PGM/PNG file to a single-channel 8-bit image; throws ParseError naming the file.
// The header's size is checked before decoding: at most kMaxImagePixels (the map limit of 16 M
// cells) and kMaxImageSide per side; a 16-bit PGM is refused.
constexpr long long kMaxImagePixels = 16LL * 1024 * 1024;
constexpr long long kMaxImageSide = 32768;
// The header check alone, on a file's bytes (map_server images, compared images): the size a
// PGM (P2/P5) or PNG header declares and the PGM's maxval; other formats pass to the decoder.
void CheckImageHeader(const std::string& path, const std::string& data);
// The header check, then OpenCV's decoder on the bytes with `flags` (cv::IMREAD_*); an empty
// image when they do not decode (the caller names what it expected).
cv::Mat DecodeImageBytes(const std::string& path, const std::string& data, int flags);
cv::Mat DecodeImageFile(const std::string& path);

// Occupancy values as in ROS nav_msgs/OccupancyGrid.
constexpr unsigned char kOccFree = 0;
constexpr unsigned char kOccOccupied = 100;
constexpr unsigned char kOccUnknown = 255;

// map_server trinary conventions (negate 0): occupied -> 0 (black), free -> 254, unknown -> 205.
struct MapServerInfo {
  std::string image;
  double resolution = 0.05;
  Point2 origin{0.0, 0.0};
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  int negate = 0;
  std::string mode = "trinary";  // trinary | scale | raw, as map_server reads them
};

// Adds <stem>.pgm and <stem>.yaml to the set; `occupancy` holds kOcc* values.
void AddMapServer(OutputSet& out, const std::string& stem, const Grid8& occupancy);
// Adds <stem>.pgm and <stem>.yaml holding a costmap (ROS costs: 0 free, 1..252 inflated, 253
// inscribed, 254 lethal) as map_server reads it: pixel 255 - cost, mode scale, thresholds
// between the cost classes, so free cells load free (0), inscribed and lethal cells occupied
// (100) and inflated cells as 1..99 in order of cost.
constexpr double kCostOccupiedThresh = 0.99;  // 252/255 < 0.99 < 253/255
constexpr double kCostFreeThresh = 0.002;     // 0 < 0.002 < 1/255
void AddMapServerCosts(OutputSet& out, const std::string& stem, const Grid8& costs);
// Adds <stem>.pgm (raw 8-bit pixels) and its map_server YAML (trinary, negate 0): the pixels as
// they are, for images that are already map_server's convention.
void AddMapServerRaw(OutputSet& out, const std::string& stem, const Grid8& pixels);
// Reads a map_server YAML + image into occupancy values (kOcc*, and 1..99 in scale mode) as ROS
// map_server does: the mean of the colour channels, `negate`, the thresholds and `mode`
// (trinary, scale, raw). Unknown keys, a missing image, a bad mode or non-finite numbers throw
// InputError naming the file and field.
Grid8 ReadMapServer(const std::string& yaml_path, MapServerInfo* info = nullptr);

// CSV row builder: doubles are written with 17 significant digits, so the same numbers give
// byte-identical files and values round-trip.
class CsvWriter {
 public:
  explicit CsvWriter(const std::vector<std::string>& header);
  CsvWriter& Col(const std::string& s);
  CsvWriter& Col(double v);
  CsvWriter& Col(long long v);
  CsvWriter& Col(int v) { return Col(static_cast<long long>(v)); }
  void EndRow();
  const std::string& str() const { return text_; }

 private:
  std::string text_;
  size_t columns_ = 0;
  size_t in_row_ = 0;
};

std::string FormatDouble(double v);

// A parsed CSV file (RFC 4180 quoting): the header and the rows, every row as long as the header.
struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int Column(const std::string& name) const;  // -1 when absent
};
// Throws ParseError naming `source` and the line for a malformed table.
CsvTable ParseCsv(const std::string& text, const std::string& source);

}  // namespace imaginav
