// What the GDAL adapters (gdal_vector.cpp, gdal_raster.cpp) share: one
// mutex for every GDAL call of the process, the drivers registered once with
// the settings that keep runs reproducible and user folders untouched, GDAL's
// messages captured instead of printed, and folders of /vsimem of their own.
// Included only by files under adapters/.
#pragma once

#include <cpl_conv.h>
#include <cpl_error.h>
#include <cpl_vsi.h>
#include <gdal.h>
#include <tiffio.h>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <string>
#include <vector>

#include "core/error.h"

namespace gf::gdal {

inline std::mutex& mutex() {
  static std::mutex m;
  return m;
}

// libtiff has one error and one warning handler for the process, and
// OpenImageIO and GDAL (GeoTIFF driver) each set theirs: with GDAL's in place
// OpenImageIO's TIFF errors would go to GDAL's log (printed, and missing
// from OpenImageIO's message). So GDAL's handlers are put in place only
// while a GDAL operation runs (TiffHandlers, under mutex()), and whatever
// was there before comes back after it.
struct GdalTiffHandlers {
  TIFFErrorHandler error = nullptr, warning = nullptr;
  bool known = false;
};
inline GdalTiffHandlers& gdal_tiff_handlers() {
  static GdalTiffHandlers h;
  return h;
}

// Registers the drivers once (call with mutex() held) and fixes what would
// make output differ from run to run (the GeoPackage's change timestamp) or
// reach beyond the files named: no network, and no .aux.xml written beside a
// user's raster (GDAL_PAM_ENABLED=NO).
inline void init() {
  static const bool done = [] {
    // The handlers before GDAL's drivers register (some set libtiff's), put back after.
    const TIFFErrorHandler error = TIFFSetErrorHandler(nullptr), warning = TIFFSetWarningHandler(nullptr);
    TIFFSetErrorHandler(error);
    TIFFSetWarningHandler(warning);
    GDALAllRegister();
    GdalTiffHandlers& h = gdal_tiff_handlers();
    h.error = TIFFSetErrorHandler(error);
    h.warning = TIFFSetWarningHandler(warning);
    h.known = h.error != error || h.warning != warning;
    CPLSetConfigOption("OGR_CURRENT_DATE", "2000-01-01T00:00:00.000Z");
    CPLSetConfigOption("OGR_GEOJSON_MAX_OBJ_SIZE", "0");
    CPLSetConfigOption("GDAL_HTTP_TIMEOUT", "1");
    CPLSetConfigOption("CPL_VSIL_CURL_ALLOWED_EXTENSIONS", "none");
    CPLSetConfigOption("GDAL_PAM_ENABLED", "NO");
    return true;
  }();
  (void)done;
}

// GDAL's messages while an operation runs: warnings are kept for the
// caller, the last failure becomes the error text.
struct Messages {
  std::vector<std::string> warnings;
  std::string failure;
};

inline void CPL_STDCALL collect(CPLErr level, CPLErrorNum, const char* msg) {
  auto* m = static_cast<Messages*>(CPLGetErrorHandlerUserData());
  if (!m || !msg) return;
  if (level == CE_Warning)
    m->warnings.emplace_back(msg);
  else if (level >= CE_Failure)
    m->failure = msg;
}

class Capture {
 public:
  Capture() { CPLPushErrorHandlerEx(collect, &messages); }
  ~Capture() { CPLPopErrorHandler(); }
  Capture(const Capture&) = delete;
  Capture& operator=(const Capture&) = delete;
  Messages messages;
  std::string why(const std::string& fallback) const { return messages.failure.empty() ? fallback : messages.failure; }
};

// A folder of /vsimem of its own, removed with everything in it.
class MemDir {
 public:
  MemDir() {
    static std::atomic<unsigned> counter{0};
    path_ = "/vsimem/gestalt-forest-" + std::to_string(counter++);
    VSIMkdir(path_.c_str(), 0755);
  }
  ~MemDir() { VSIRmdirRecursive(path_.c_str()); }
  MemDir(const MemDir&) = delete;
  MemDir& operator=(const MemDir&) = delete;
  const std::string& path() const { return path_; }
  // Puts `bytes` in the folder as `name`; returns its path.
  std::string put(const std::string& name, std::string bytes) {
    const std::string p = path_ + "/" + name;
    // GDAL takes the buffer (TRUE) and frees it with VSIFree with the file.
    auto* data = static_cast<GByte*>(VSIMalloc(bytes.size() ? bytes.size() : 1));
    if (!data) throw InputError(name, "out of memory");
    std::copy(bytes.begin(), bytes.end(), data);
    VSILFILE* f = VSIFileFromMemBuffer(p.c_str(), data, bytes.size(), TRUE);
    if (!f) {
      VSIFree(data);
      throw InputError(name, "cannot hand the file to GDAL");
    }
    VSIFCloseL(f);
    return p;
  }
  // The bytes of the file `name` in the folder into `bytes`; false when there is none.
  bool get(const std::string& name, std::string& bytes) const {
    vsi_l_offset size = 0;
    GByte* data = VSIGetMemFileBuffer((path_ + "/" + name).c_str(), &size, FALSE);
    if (!data) return false;
    bytes.assign(reinterpret_cast<const char*>(data), static_cast<std::size_t>(size));
    return true;
  }

 private:
  std::string path_;
};

// GDAL's libtiff handlers for the life of the object (construct after
// init(), under mutex()); the ones before it are restored at the end. GDAL
// may set its handlers only when its GeoTIFF driver first works: they are
// taken then, for the next time.
class TiffHandlers {
 public:
  TiffHandlers() {
    const GdalTiffHandlers& h = gdal_tiff_handlers();
    outer_error_ = h.known ? TIFFSetErrorHandler(h.error) : TIFFSetErrorHandler(nullptr);
    outer_warning_ = h.known ? TIFFSetWarningHandler(h.warning) : TIFFSetWarningHandler(nullptr);
    if (!h.known) {  // nothing of GDAL's yet: leave the outer ones in place
      TIFFSetErrorHandler(outer_error_);
      TIFFSetWarningHandler(outer_warning_);
    }
  }
  ~TiffHandlers() {
    GdalTiffHandlers& h = gdal_tiff_handlers();
    const TIFFErrorHandler error = TIFFSetErrorHandler(outer_error_), warning = TIFFSetWarningHandler(outer_warning_);
    if (!h.known && (error != outer_error_ || warning != outer_warning_)) {
      h.error = error;
      h.warning = warning;
      h.known = true;
    }
  }
  TiffHandlers(const TiffHandlers&) = delete;
  TiffHandlers& operator=(const TiffHandlers&) = delete;

 private:
  TIFFErrorHandler outer_error_ = nullptr, outer_warning_ = nullptr;
};

// Closes a dataset at the end of a scope.
struct DatasetCloser {
  GDALDatasetH ds = nullptr;
  ~DatasetCloser() {
    if (ds) GDALClose(ds);
  }
};

}  // namespace gf::gdal
