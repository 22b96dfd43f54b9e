// Driving a model from a recording: a column that names the output of a DriveCycle instance
// (for the Volt, cycle.v_target) becomes that instance's table, the way --cycle swaps its file.
#pragma once
#include <set>
#include <string>
#include <vector>

#include "core/declarations.hpp"
#include "core/library.hpp"
#include "diagnose/recording.hpp"

namespace lever::diagnose {

class RecordingDrive {
 public:
  explicit RecordingDrive(const Recording& recording) : recording_(recording) {}
  ~RecordingDrive();  // removes the temporary tables
  RecordingDrive(const RecordingDrive&) = delete;
  RecordingDrive& operator=(const RecordingDrive&) = delete;

  // The NetlistEdit: drive_inputs, stop_at_end, and the output interval set to the recording's
  // median sample spacing when that is finer than the netlist's.
  void apply(Netlist& netlist, const Library& library);
  // Points every top-level DriveCycle whose output the recording holds at a temporary CSV of that column.
  void drive_inputs(Netlist& netlist, const Library& library);
  // Points every top-level instance that reads a recorded channel (a text parameter `channel`
  // naming one of the recording's context channels, else one of its columns, and a `file` table:
  // RecordedSignal, ElevationGrade, RecordedShaftTorque) at a temporary CSV of that channel, and
  // sets its `bound` to 1 if it has one. A type with a `present_file` also gets a table of 1
  // where the channel is present and 0 where it is missing (a gap, an excluded defect). A type
  // with a `distance_step` > 0 reads the channel over the distance the driving speed covers
  // (elevation_over_distance.hpp), where the recording drives a speed.
  // Called last, after any candidate effect has added its instances.
  void bind_context(Netlist& netlist, const Library& library);
  // Sets the stop time to the recording's last time (InputError when that is not after the start).
  void stop_at_end(Netlist& netlist) const;

  // Columns found to drive an input by apply(); every other column is a measurement.
  bool drives(const std::string& column) const { return driven_.count(column) > 0; }
  const std::set<std::string>& driven() const { return driven_; }

 private:
  // Writes `column` over time to a temporary table (removed with this object) and sets the
  // instance's `file` to it.
  void point_at_table(InstanceDecl& instance, const RecordingColumn& column, const std::string& where);
  // The recorded speed that drives the model (a driven column in m/s), null when none does.
  const RecordingColumn* driven_speed() const;

  const Recording& recording_;
  std::set<std::string> driven_;
  std::vector<std::string> files_;
};

}  // namespace lever::diagnose
