#pragma once
// A model of the host CPU's time for one frame's host work, so that the simulation can
// let the host take time (the next reference goes down that much later) independently
// of how fast the machine running the simulation is. Calibrated on thesis table 6.9:
// on an AMD K7 at 1300 MHz the stages after matching took outlier rejection 0.340 s,
// motion estimation 0.060 s and mosaic construction 0.210 s per 420×288 frame. The
// image-sized work (texture energy maps, mosaic warping) scales with the frame area;
// `speedup` says how much faster the modelled host is than that K7.
#include <opencv2/core.hpp>

namespace uwme::host {

struct HostCpuTime {
  double outlier_us = 0, estimate_us = 0, mosaic_us = 0;
  double total_us() const { return outlier_us + estimate_us + mosaic_us; }
};

struct HostCpuModel {
  double speedup = 60;  // vs the thesis' K7-1300 (table 6.9)

  HostCpuTime frame_time(cv::Size frame) const {
    constexpr double kK7OutlierUs = 340e3, kK7EstimateUs = 60e3, kK7MosaicUs = 210e3;
    constexpr double kThesisArea = 420.0 * 288.0;
    const double area = static_cast<double>(frame.area()) / kThesisArea;
    return {kK7OutlierUs * area / speedup, kK7EstimateUs / speedup, kK7MosaicUs * area / speedup};
  }
};

}  // namespace uwme::host
