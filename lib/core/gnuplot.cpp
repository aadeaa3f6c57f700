#include "core/gnuplot.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <filesystem>

#include "core/error.h"

namespace imaginav {

namespace fs = std::filesystem;

std::string GnuplotFigure::FullScript() const {
  // The PDF at 100 px to the inch, its fonts at the PNG's size relative to the figure.
  char inches[64];
  std::snprintf(inches, sizeof inches, "%.2fin,%.2fin", width / 100.0, height / 100.0);
  return "# " + name + ".png and " + name + ".pdf, drawn by imaginav; run `gnuplot " + name +
         ".gp` here to redraw them.\nset terminal pngcairo size " + std::to_string(width) + "," +
         std::to_string(height) + " font 'sans,10' noenhanced\nset output " +
         GnuplotQuote(name + ".png") + "\n" + script + "\nset terminal pdfcairo size " + inches +
         " font 'sans,7' noenhanced\nset output " + GnuplotQuote(name + ".pdf") +
         "\nreplot\nunset output\n";
}

std::string GnuplotQuote(const std::string& text) {
  // Single quotes: gnuplot substitutes neither backquotes (`command`) nor macros (@name) inside
  // them, and knows no escape there but the doubled quote. A line break would end the string
  // and the command with it, so every control character becomes a space.
  std::string q = "'";
  for (char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\'')
      q += "''";
    else
      q += u < 0x20 || u == 0x7f ? ' ' : c;
  }
  return q + "'";
}

std::string GnuplotLines(const std::vector<std::string>& lines) {
  // Single-quoted lines joined by the constant "\n": no text reaches a double-quoted string,
  // where gnuplot would run a backquoted command.
  std::string q;
  for (size_t i = 0; i < lines.size(); ++i) q += (i ? ".\"\\n\"." : "") + GnuplotQuote(lines[i]);
  return q.empty() ? "''" : q;
}

std::string GnuplotColor(double b, double g, double r) {
  char buf[16];
  auto byte = [](double v) { return static_cast<unsigned>(std::max(0.0, std::min(255.0, v))); };
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", byte(r), byte(g), byte(b));
  return buf;
}

namespace {

// A scratch folder under the system temporary folder, removed with the object.
class ScratchDir {
 public:
  ScratchDir() {
    std::string pattern = (fs::temp_directory_path() / "imaginav_gnuplot_XXXXXX").string();
    if (!::mkdtemp(pattern.data()))
      throw IoError(fs::temp_directory_path().string(), "", "", "cannot create a scratch folder");
    path_ = pattern;
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace

RenderedFigure RenderGnuplot(const GnuplotFigure& figure) {
  const ScratchDir dir;
  const std::string script = figure.name + ".gp";
  WriteFileAtomic((fs::path(dir.path()) / script).string(), figure.FullScript());
  for (const auto& [file, contents] : figure.data)
    WriteFileAtomic((fs::path(dir.path()) / file).string(), contents);
  const std::string err_file = (fs::path(dir.path()) / "gnuplot.err").string();
  const pid_t pid = ::fork();
  if (pid < 0) throw IoError("gnuplot", "", "", "cannot start a process");
  if (pid == 0) {
    const int fd = ::open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, STDERR_FILENO);
      ::dup2(fd, STDOUT_FILENO);
    }
    if (::chdir(dir.path().c_str()) != 0) ::_exit(126);
    ::execlp("gnuplot", "gnuplot", script.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  const std::string png = (fs::path(dir.path()) / (figure.name + ".png")).string();
  const std::string pdf = (fs::path(dir.path()) / (figure.name + ".pdf")).string();
  const bool ok =
      WIFEXITED(status) && WEXITSTATUS(status) == 0 && fs::exists(png) && fs::exists(pdf);
  if (!ok) {
    if (WIFEXITED(status) && WEXITSTATUS(status) == 127)
      throw IoError("gnuplot", "", "",
                    "not found on PATH; `make deps` installs it (Debian package gnuplot-nox)");
    // gnuplot ends its report with `"NAME.gp" line N: what went wrong`.
    const std::string last = LastLineOf(err_file);
    throw IoError("gnuplot", figure.name + ".gp", "",
                  "failed" + (last.empty() ? std::string() : ": " + last));
  }
  // cairo stamps the PDF with the time it was drawn; a fixed stamp of the same length keeps the
  // file's offsets and makes the same figure the same bytes.
  std::string pdf_bytes = ReadFile(pdf);
  const std::string stamp = "/CreationDate (D:";
  const size_t at = pdf_bytes.find(stamp);
  if (at != std::string::npos && at + stamp.size() + 14 <= pdf_bytes.size())
    pdf_bytes.replace(at + stamp.size(), 14, "19700101000000");
  return {ReadFile(png), std::move(pdf_bytes)};
}

void AddGnuplotFigure(OutputSet& out, const std::string& folder, const GnuplotFigure& figure) {
  const std::string prefix = folder.empty() ? "" : folder + "/";
  RenderedFigure r = RenderGnuplot(figure);
  out.Add(prefix + figure.name + ".png", std::move(r.png));
  out.Add(prefix + figure.name + ".pdf", std::move(r.pdf));
  out.Add(prefix + figure.name + ".gp", figure.FullScript());
  for (const auto& [file, contents] : figure.data) out.Add(prefix + file, contents);
}

}  // namespace imaginav
