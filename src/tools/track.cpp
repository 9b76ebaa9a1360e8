// yamabico_track: runs the core tracker on image files and prints one JSON line per image,
//   {"file", "visible", "cx", "cy", "bbox": [x, y, w, h], "area", "size_measure", "size_height",
//    "position", "size", "state", "state_index", "width", "height"}
// in pixels (cx, cy: centroid; size_measure: blob height / image height, see Detection::size_height);
// position and size are words ("left" / "centre" / "right", "small" / "medium" / "large") and, like
// the pixel values, null when the target is not visible; state is the vision state's name. The images are taken as one
// sequence: a lost state says on which side the target was seen in the images before.
// The last line is a summary object: {"images", "visible", "errors", "states": {name: count}}.
#include <opencv2/imgcodecs.hpp>

#include <map>
#include <vector>

#include "cli.h"
#include "yamabico_rl/common/atomic_file.h"
#include "yamabico_rl/vision/blob_tracker.h"
#include "yamabico_rl/vision/debug_draw.h"
#include "yamabico_rl/vision/vision_state.h"

using namespace yamabico_rl;
using nlohmann::json;

static const char* kUsage =
    "usage: yamabico track IMAGE... [--config TRACKER_YAML] [--debug DIR]\n"
    "  IMAGE...      image files (anything OpenCV reads: png, jpg, ppm, ...), taken as one sequence\n"
    "  --config FILE tracker parameters (default config/tracker.yaml)\n"
    "  --debug DIR   also write the debug image of each input as DIR/<name>_debug.png\n";

int main(int argc, char** argv) {
  return cli::run(kUsage, [&] {
    const cli::Args args(argc, argv, {"config", "debug"});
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
