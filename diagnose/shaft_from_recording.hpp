// The shaft as recorded (docs/diagnose.md): where a recording measures a machine's torque, the
// machine is commanded with it and the drive line still gets what the model's controller asked
// (a RecordedShaftTorque between them, libraries/effects/candidates.toml). The pack then sees the power
// the car really drew at the shaft, so an electrical load is fitted from the electrical channels
// alone, and not also from a hill, a payload or a braking habit the mechanical model lacks; the
// mechanical model is judged by the torque it asked for against the recorded torque.
#pragma once
#include <map>
#include <string>

#include "core/declarations.hpp"
#include "core/library.hpp"
#include "diagnose/recording.hpp"

namespace lever::diagnose {

inline const std::string kShaftType = "RecordedShaftTorque";
inline const std::string kMachineType = "MotorGenerator";

// Splits every top-level MotorGenerator whose `tau` the recording measures (and whose tau_cmd a
// connection drives) at its shaft, unless the column map says `drive_shaft = false` for it. Returns, per measured column, the variable it is compared with
// instead of its own name: "motor.tau" -> "motor_recorded_shaft.tau_asked". The inserted
// instances read the recorded column once RecordingDrive::bind_context binds them. A split
// model's Driver instances follow the recorded speed ten times as closely (the machine must turn
// as the recording's did).
std::map<std::string, std::string> shaft_from_recording(Netlist& netlist, const Library& library, const Recording& recording);

}  // namespace lever::diagnose
