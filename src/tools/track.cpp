// yamabico_track: runs the core tracker on image files and prints one JSON line per image,
//   {"file", "visible", "cx", "cy", "bbox": [x, y, w, h], "area", "size_measure", "size_height",
//    "position", "size", "state", "state_index", "width", "height"}
// in pixels (cx, cy: centroid; size_measure: blob height / image height, see Detection::size_height);
// position and size are words ("left" / "centre" / "right", "small" / "medium" / "large") and, like
// the pixel values, null when the target is not visible; state is the vision state's name. The images are taken as one
// sequence: a lost state says on which side the target was seen in the images before.
// The last line is a summary object: {"images", "visible", "errors", "states": {name: count}}.
//
// With --calibrate it proposes the colour box (hue/sat/val bounds) from the images instead, each with
// a rectangle on the target (--roi, or drawn with the mouse with --select), writes what the box selects
// beside each image (<name>_mask.png: white inside the box, the ROI outlined in grey) and a tracker
// config with those bounds (--out, default tracker_calibrated.yaml: the --config file with its six
// colour values replaced), and tracks each image with it. One JSON line per image
// {file, roi, target_pixels, coverage, outside, mask, visible, state, cx, bbox}, then
// {calibrated: {hue_min, ...}, hue_peak, coverage, outside, warnings, config} (vision/colour_calibration.h).
#include <opencv2/highgui.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "cli.h"
#include "yamabico_rl/common/atomic_file.h"
#include "yamabico_rl/vision/blob_tracker.h"
#include "yamabico_rl/vision/colour_calibration.h"
#include "yamabico_rl/vision/debug_draw.h"
#include "yamabico_rl/vision/vision_state.h"

using namespace yamabico_rl;
using nlohmann::json;

static const char* kUsage =
    "usage: yamabico track IMAGE... [--config TRACKER_YAML] [--debug DIR]\n"
    "       yamabico track --calibrate IMAGE... (--roi x,y,w,h [--roi ...] | --select) [--out FILE]\n"
    "                      [--config TRACKER_YAML]\n"
    "  IMAGE...      image files (anything OpenCV reads: png, jpg, ppm, ...), taken as one sequence\n"
    "  --config FILE tracker parameters (default config/tracker.yaml); with --calibrate the file whose\n"
    "                colour bounds are replaced\n"
    "  --debug DIR   also write the debug image of each input as DIR/<name>_debug.png\n"
    "  --calibrate   propose hue/sat/val bounds from the images of your target (see docs/TRACKER.md)\n"
    "  --roi x,y,w,h [px] a rectangle on the target: once for every image, or once per image in order\n"
    "  --select      draw the rectangle on each image with the mouse (needs a display; Enter to accept)\n"
    "  --out FILE    the calibrated tracker config (default tracker_calibrated.yaml)\n";

namespace {

std::string stemOf(const std::string& file) {
  const size_t slash = file.find_last_of('/');
  std::string base = slash == std::string::npos ? file : file.substr(slash + 1);
  return base.substr(0, base.find_last_of('.'));
}

std::string dirOf(const std::string& file) {
  const size_t slash = file.find_last_of('/');
  return slash == std::string::npos ? "." : file.substr(0, slash);
}

cv::Rect parseRoi(const std::string& s) {
  int x, y, w, h;
  char tail;
  if (std::sscanf(s.c_str(), "%d,%d,%d,%d%c", &x, &y, &w, &h, &tail) != 4 || w <= 0 || h <= 0 || x < 0 || y < 0) {
    throw cli::UsageError("--roi expects x,y,w,h in pixels with w, h > 0, got '" + s + "'");
  }
  return cv::Rect(x, y, w, h);
}

std::string readText(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The base config's text with the six colour values replaced (comments and every other key kept) and
// a header saying where they came from.
std::string calibratedYaml(const std::string& base, const std::string& base_path, const vision::CalibrationResult& r,
                           const std::vector<std::string>& files) {
  const std::pair<const char*, int> values[] = {{"hue_min", r.hue_min}, {"hue_max", r.hue_max}, {"sat_min", r.sat_min},
                                                {"sat_max", r.sat_max}, {"val_min", r.val_min}, {"val_max", r.val_max}};
  std::istringstream in(base);
  std::ostringstream out;
  std::ostringstream names;
  for (size_t i = 0; i < files.size(); ++i) names << (i ? ", " : "") << files[i];
  out << "# Colour bounds calibrated by `yamabico track --calibrate` on " << files.size() << " image(s): " << names.str()
      << "\n# target hue " << r.hue_peak << "; " << std::lround(1000 * r.coverage) / 10.0
      << " % of the target's pixels and " << std::lround(1000 * r.outside) / 10.0
      << " % of the background inside the box. The rest as in " << base_path << ".\n";
  std::map<std::string, bool> done;
  std::string line;
  while (std::getline(in, line)) {
    for (const auto& [key, value] : values) {
      const std::string k = std::string(key) + ":";
      if (line.compare(0, k.size(), k) != 0) continue;
      // key: value   # comment  ->  key: new   # comment
      size_t v0 = k.size();
      while (v0 < line.size() && line[v0] == ' ') ++v0;
      size_t v1 = v0;
      while (v1 < line.size() && line[v1] != ' ' && line[v1] != '#') ++v1;
      std::string text = std::to_string(value);
      line = line.substr(0, v0) + text + std::string(v1 - v0 > text.size() ? v1 - v0 - text.size() : 0, ' ') +
             line.substr(v1);
      done[key] = true;
    }
    out << line << "\n";
  }
  for (const auto& [key, value] : values) {
    if (!done[key]) out << key << ": " << value << "  # calibrated\n";
  }
  return out.str();
}

int calibrate(const cli::Args& args) {
  const std::vector<std::string>& files = args.positional();
  if (files.empty()) throw cli::UsageError("--calibrate needs images of the target");
  const std::vector<std::string> rois = args.all("roi");
  const bool select = args.has("select");
  if (select == !rois.empty()) throw cli::UsageError("--calibrate needs either --roi x,y,w,h or --select");
  if (!select && rois.size() != 1 && rois.size() != files.size()) {
    throw cli::UsageError("give one --roi for every image or one per image (" + std::to_string(files.size()) +
                          " images, " + std::to_string(rois.size()) + " --roi)");
  }
  if (select && !std::getenv("DISPLAY")) {
    throw cli::UsageError("--select draws the rectangle in a window and needs a display (DISPLAY is unset); "
                          "give --roi x,y,w,h instead");
  }
  const std::string base_path = args.str("config", cli::configPath("tracker.yaml"));
  vision::TrackerConfig base;
  loadYamlParams(base_path, base);
  base.check();
  std::vector<vision::CalibrationImage> images;
  for (size_t i = 0; i < files.size(); ++i) {
    vision::CalibrationImage im;
    im.name = files[i];
    im.bgr = cv::imread(files[i], cv::IMREAD_COLOR);
    if (im.bgr.empty()) throw std::runtime_error("cannot read the image '" + files[i] + "'");
    if (select) {
      im.roi = cv::selectROI("yamabico track --calibrate: draw a rectangle on the target, then Enter", im.bgr, true);
      if (im.roi.area() <= 0) throw std::runtime_error("no rectangle drawn on '" + files[i] + "'");
    } else {
      im.roi = parseRoi(rois.size() == 1 ? rois[0] : rois[i]);
    }
    images.push_back(im);
  }
  if (select) cv::destroyAllWindows();
  const vision::CalibrationResult r = vision::calibrateColour(images);
  const vision::TrackerConfig calibrated = vision::withCalibration(base, r);
  const std::string out = args.str("out", "tracker_calibrated.yaml");
  writeFileAtomically(out, calibratedYaml(readText(base_path), base_path, r, files));
  vision::TrackerConfig check;  // the file loads as the node and `track --config` will load it
  loadYamlParams(out, check);
  check.check();
  if (check.hue_min != calibrated.hue_min || check.sat_min != calibrated.sat_min || check.val_min != calibrated.val_min) {
    throw std::runtime_error("'" + out + "' does not hold the calibrated bounds (" + base_path +
                             " has them in another form?)");
  }

  vision::BlobTracker tracker(calibrated);
  vision::VisionState state(calibrated.state);
  for (size_t i = 0; i < images.size(); ++i) {
    const vision::CalibrationImage& im = images[i];
    cv::Mat mask = vision::calibrationMask(im.bgr, r);
    cv::rectangle(mask, im.roi, cv::Scalar(128), std::max(1, im.bgr.cols / 320));
    const std::string mask_path = dirOf(im.name) + "/" + stemOf(im.name) + "_mask.png";
    std::vector<uchar> png;
    cv::imencode(".png", mask, png);
    writeFileAtomically(mask_path, std::string(png.begin(), png.end()));
    state.reset();
    const vision::Detection d = tracker.detect(im.bgr, vision::Encoding::Bgr8);
    const int s = state.update(d.visible, d.cx_norm, d.size_measure);
    json line = {{"file", im.name},
                 {"roi", {im.roi.x, im.roi.y, im.roi.width, im.roi.height}},
                 {"target_pixels", r.images[i].target_pixels},
                 {"coverage", r.images[i].coverage},
                 {"outside", r.images[i].outside},
                 {"mask", mask_path},
                 {"visible", d.visible},
                 {"state", vision::stateName(s)}};
    if (d.visible) {
      line["cx"] = d.cx;
      line["bbox"] = {d.bbox.x, d.bbox.y, d.bbox.width, d.bbox.height};
    }
    std::cout << line.dump() << "\n";
  }
  for (const std::string& w : r.warnings) std::cerr << "track --calibrate: warning: " << w << "\n";
  std::cerr << "track --calibrate: hue " << r.hue_min << ".." << r.hue_max << ", saturation >= " << r.sat_min
            << ", value >= " << r.val_min << " -> " << out << "\n";
  json summary;
  summary["calibrated"] = {{"hue_min", r.hue_min}, {"hue_max", r.hue_max}, {"sat_min", r.sat_min},
                           {"sat_max", r.sat_max}, {"val_min", r.val_min}, {"val_max", r.val_max}};
  summary["hue_peak"] = r.hue_peak;
  summary["target_pixels"] = r.target_pixels;
  summary["coverage"] = r.coverage;
  summary["outside"] = r.outside;
  summary["warnings"] = r.warnings;
  summary["config"] = out;
  std::cout << summary.dump() << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return cli::run(kUsage, [&] {
    const cli::Args args(argc, argv, {"config", "debug", "roi", "out"}, {"calibrate", "select"});
    if (args.has("calibrate")) return calibrate(args);
    if (args.has("roi") || args.has("out") || args.has("select")) {
      throw cli::UsageError("--roi, --select and --out go with --calibrate");
    }
    if (args.positional().empty()) throw cli::UsageError("no image given");
    vision::TrackerConfig config;
    loadYamlParams(args.str("config", cli::configPath("tracker.yaml")), config);
    config.check();
    vision::BlobTracker tracker(config);
    vision::VisionState state(config.state);
    const std::string debug_dir = args.str("debug");

    int visible = 0, errors = 0;
    std::map<std::string, int> states;
    cv::Mat debug;
    for (const std::string& file : args.positional()) {
      json line;
      line["file"] = file;
      const cv::Mat image = cv::imread(file, cv::IMREAD_COLOR);  // 8-bit BGR, whatever the file holds
      if (image.empty()) {
        line["error"] = "cannot read the image";
        std::cerr << "track: cannot read '" << file << "'\n";
        ++errors;
        std::cout << line.dump() << "\n";
        continue;
      }
      const vision::Detection d = tracker.detect(image, vision::Encoding::Bgr8);
      const int s = state.update(d.visible, d.cx_norm, d.size_measure);
      line["visible"] = d.visible;
      if (d.visible) {
        line["cx"] = d.cx;
        line["cy"] = d.cy;
        line["bbox"] = {d.bbox.x, d.bbox.y, d.bbox.width, d.bbox.height};
        line["area"] = d.area;
        line["size_measure"] = d.size_measure;
        line["size_height"] = d.size_height;
        line["position"] = vision::positionName(vision::statePosition(s));
        line["size"] = vision::sizeName(vision::stateSize(s));
        ++visible;
      } else {
        for (const char* k : {"cx", "cy", "bbox", "area", "size_measure", "size_height", "position", "size"}) {
          line[k] = nullptr;
        }
      }
      line["state"] = vision::stateName(s);
      line["state_index"] = s;
      line["width"] = image.cols;
      line["height"] = image.rows;
      ++states[vision::stateName(s)];
      if (!debug_dir.empty()) {
        vision::drawDebugImage(image, vision::Encoding::Bgr8, d, s, tracker, debug);
        std::string base = file.substr(file.find_last_of('/') + 1);
        base = base.substr(0, base.find_last_of('.'));
        std::vector<uchar> png;
        cv::imencode(".png", debug, png);
        const std::string path = debug_dir + "/" + base + "_debug.png";
        writeFileAtomically(path, std::string(png.begin(), png.end()));
        line["debug_image"] = path;
      }
      std::cout << line.dump() << "\n";
    }
    json summary;
    summary["images"] = args.positional().size();
    summary["visible"] = visible;
    summary["errors"] = errors;
    summary["states"] = states;
    std::cout << summary.dump() << std::endl;
    std::cerr << "track: " << args.positional().size() << " images, target visible in " << visible << "\n";
    return errors > 0 ? 1 : 0;
  });
}
