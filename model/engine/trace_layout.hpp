// What a run traces, kept as it is traced, so the VCD comes with a GTKWave save file that opens it
// with every signal in its part's group and each node's state shown by name.
#pragma once

#include <string>
#include <systemc>
#include <type_traits>
#include <vector>

namespace we::model {

class TraceLayout {
 public:
  explicit TraceLayout(sc_core::sc_trace_file* file) : file_(file) {}

  // Traces `signal` as `name` into the file, shown in `group`; a `state` is shown through the
  // state filter (state_filter()), anything else in decimal.
  template <class T>
  void add(const sc_core::sc_signal<T>& signal, const std::string& name, const std::string& group, bool state = false) {
    sc_core::sc_trace(file_, signal, name);
    signals_.push_back({name, group, state, std::is_same_v<T, bool> ? 1 : static_cast<int>(8 * sizeof(T))});
  }

  // A GTKWave save file: the dump file and the filter file named as given (beside it), one group
  // a part in the order traced, zoomed to show `span` (the simulated time) whole.
  std::string gtkw(const std::string& vcd_file, const std::string& filter_file, const sc_core::sc_time& span) const;

 private:
  struct Signal {
    std::string name, group;
    bool state;
    int bits;  // as the VCD writes it (a bool is one)
  };
  sc_core::sc_trace_file* file_;
  std::vector<Signal> signals_;
};

// The translate filter file of the nodes' `state` signal: each value and its name.
std::string state_filter();

}  // namespace we::model
