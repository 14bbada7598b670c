#pragma once
// Loosely-timed view of the board controller (thesis fig. 6.1's control unit; RTL view
// board_controller.h): the sequencing of frames through the blocks, the corner-list RAM,
// the PCI job queue, the host registers and the per-frame monitors (docs/tlm.md).
//   field_status  (target) the frame grabber's fields (FieldLt): a field's first line
//                 opens its monitor, its last line waits for its corner list;
//   corner_list   (target) the corner detector's lists (CornerListLt): the list goes
//                 into a free bank of the two-bank corner-list RAM as its read-out
//                 starts, or is lost (both in use); the frame joins the matching queue;
//   match thread  once the list is ready and the host's reference for the frame is in
//                 the reference memory (or the host said "none"): selects the frame's
//                 memory and loads the prediction registers in the address generator
//                 (ag_control), sends the list to the matcher (match) and writes the
//                 kept pairs as pair records (pair_record.h); with the texture unit on
//                 the board (texture_on_board) it then sends them, each with its
//                 predicted search-window centre, to the texture unit (texture) and
//                 appends its decision word to each record;
//   PCI thread    one DMA job at a time on `dma`, in the order they were asked for (the
//                 RTL's job queue): prediction + reference down after a host command,
//                 pair records + current image up after a frame's last result; each
//                 starts on a PCI clock edge and waits its annotated time. After the
//                 image the frame memory goes back to the grabber (grabber_control) and
//                 done_frames_o counts the frame.
// The reference image goes into the reference memory (ld_mem, the loader), the current
// image is read from its frame memory (up_mem0/1, the uploader), both through DMI: the
// SDRAM's part is hidden behind the PCI. Host registers (cmd_toggle_i, cmd_has_ref_i,
// cmd_keep_ref_i)// and status registers (done_*) are the RTL's signals, so testbench/host_driver.h drives
// both views unchanged; per-frame timing goes into rtl::FrameMonitor as in the RTL.
#include <cstdint>
#include <deque>
#include <map>
#include <vector>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>

#include "reference_model/accelerator.h"
#include "systemc_modules/board_controller/frame_monitor.h"
#include "systemc_modules/board_protocol/board_protocol.h"
#include "systemc_modules/common/sc_compat.h"
#include "systemc_modules/corner_detector/corner_detector_lt.h"
#include "systemc_modules/frame_grabber/frame_grabber_lt.h"
#include "systemc_modules/matcher/matcher_lt.h"
#include "systemc_modules/texture_unit/texture_unit_lt.h"

namespace uwme::tlmv {

struct BoardControllerLtParams {
  int width = 420, height = 288;
  int max_points = 256;                 // the pair RAM's records (the host-memory map)
  double pixel_hz = 8.0e6, memory_hz = 400.0e6 / 3.0, pci_hz = 33.0e6;
  int pci_bytes_per_clock = 1;
  bool texture_on_board = false;        // partition.texture = board: `texture` is bound
};

class BoardControllerLt : public sc_core::sc_module {
 public:
  using Initiator = tlm_utils::simple_initiator_socket<BoardControllerLt>;
  tlm_utils::simple_target_socket<BoardControllerLt> field_status{"field_status"}, corner_list{"corner_list"};
  Initiator grabber_control{"grabber_control"}, ag_control{"ag_control"}, match{"match"}, dma{"dma"},
      up_mem0{"up_mem0"}, up_mem1{"up_mem1"}, ld_mem{"ld_mem"};
  // The texture unit (TextureFrameLt), bound only with texture_on_board.
  tlm_utils::simple_initiator_socket_optional<BoardControllerLt> texture{"texture"};
  // Host registers: the RTL board's command and status signals.
  sc_core::sc_in<bool> cmd_toggle_i{"cmd_toggle_i"}, cmd_has_ref_i{"cmd_has_ref_i"}, cmd_keep_ref_i{"cmd_keep_ref_i"};
  sc_core::sc_out<std::uint32_t> done_frames_o{"done_frames_o"}, done_pairs_o{"done_pairs_o"};
  sc_core::sc_out<bool> done_dropped_o{"done_dropped_o"};

  UWME_SC_HAS_PROCESS(BoardControllerLt);
  BoardControllerLt(const sc_core::sc_module_name& name, const BoardControllerLtParams& params);

  // The host RAM layout, the same as the RTL board's (board_protocol.h).
  const board::HostMemoryMap& host_map() const { return host_map_; }
  const std::map<int, rtl::FrameMonitor>& monitors() const { return monitors_; }

 private:
  // DownPrediction ends a command that keeps the reference (cmd_keep_ref_i), DownImage the others.
  enum class Job { DownPrediction, DownPredictionKept, DownImage, UpPairs, UpImage, DoneDropped };
  struct PciJob {
    Job job;
    int frame;
    int memory;
  };
  struct Pending {  // a captured frame on its way through the board
    int frame = 0;
    int memory = 0;
    bool dropped = false;
    bool stored = false;          // its field is in frame memory `memory`
    int list = -1;                // its corner-list bank's entry in list_release_, -1: lost
    sc_core::sc_time corners_ready;
    std::vector<Corner> corners;
  };
  enum class Ref { Pending, None, Ready };  // the host's reference for a frame

  static double us(const sc_core::sc_time& t) { return t.to_seconds() * 1e6; }
  void end_of_elaboration() override;
  void on_field(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay);
  void on_corner_list(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay);
  void on_command();
  void match_thread();
  // Matches frame p, the pair records into pair_records_.
  void match_frame(Pending& p, rtl::FrameMonitor& mon);
  // The texture unit's decision on the kept pairs of frame p (in record order).
  std::vector<rtl::PairTextureWord> decide_texture(const Pending& p, const std::vector<MatchResult>& results,
                                                   rtl::FrameMonitor& mon);
  void encode_pairs(int frame, const std::vector<MatchResult>& results, const std::vector<rtl::PairTextureWord>& texture,
                    rtl::FrameMonitor& mon);
  void release_memory(int memory);
  void queue(Job job, int frame, int memory = 0);
  void pci_thread();
  void run_job(const PciJob& j);
  sc_core::sc_time transfer(const PciJob& j);  // starts the job's DMA block: its annotated time
  void finish_job(const PciJob& j);

  BoardControllerLtParams params_;
  board::HostMemoryMap host_map_;
  sc_core::sc_time t_pix_, t_mem_, t_pci_;
  std::uint8_t* frame_memory_[FrameGrabberLt::kMemories] = {nullptr, nullptr};  // the uploader's DMI
  std::uint8_t* reference_memory_ = nullptr;                                     // the loader's DMI

  // The field the grabber is capturing, until its corner list comes.
  FieldLt field_;
  // Corner-list RAM (two banks, as the RTL's): when each written list frees its bank
  // (SC_MAX_TIME until the matcher knows). A list read out while two are in use is lost.
  static constexpr int kListBanks = board::kCornerListBanks;
  std::vector<sc_core::sc_time> list_release_;
  int lists_in_use(const sc_core::sc_time& at) const;
  // Frames after capture, in order; the matching queue.
  std::deque<Pending> captured_;
  sc_core::sc_event captured_event_;
  // References: command i is for frame i; state per command.
  std::map<int, Ref> refs_;
  int commands_ = 0;
  bool cmd_seen_ = false;
  sc_core::sc_event ref_event_;
  std::map<int, board::PredictionBytes> predictions_;  // per reference, as it came down
  // PCI.
  std::deque<PciJob> jobs_;
  sc_core::sc_event job_event_;
  std::map<int, std::vector<std::uint8_t>> pair_records_;  // per frame, the header + records
  std::vector<std::uint8_t> down_image_;  // the reference on its way into the reference memory
  std::uint32_t done_frames_ = 0;

  std::map<int, rtl::FrameMonitor> monitors_;
};

}  // namespace uwme::tlmv
