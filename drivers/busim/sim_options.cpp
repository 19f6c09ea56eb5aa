#include "drivers/busim/sim_options.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "drivers/dynamixel/packet.h"
#include "drivers/dynamixel/serial_port.h"

namespace skygraph::busim {

const char* kBusimUsage =
    "usage: skygraph-busim [--ids LIST | --servos N] [--sensor-id ID | --no-sensor]\n"
    "                      [--baud B] [--path-file FILE] [--ir-distance M] [--log]\n"
    "                      [--missing LIST] [--checksum-every K] [--late MS]\n"
    "                      [--overload ID] [--overheat ID] [--cut-short ID] [--mute-after N]\n"
    "                      [--faults-after N] [--backend first-order|spider]\n"
    "                      [--clock real|lockstep] [--wall-distance M] [--stepper quick|exact]\n"
    "  Opens a pseudo-terminal and answers Dynamixel Protocol 1.0 on it as AX-12 servos\n"
    "  (default: the King Spider's ids 1..18) and an AX-S1 sensor (default id 100), until\n"
    "  SIGINT or SIGTERM. Prints the terminal's path on stdout (--path-file: writes it there).\n"
    "  --baud: the simulated servos' line rate (default 1000000); a driver at another rate\n"
    "  gets no answer. LIST: ids and ranges, as 1-6,9. --ir-distance: metres to the wall.\n"
    "  Faults: --missing ids never answer; --checksum-every K: every K-th reply has a wrong\n"
    "  checksum; --late MS: replies wait MS ms; --overload/--overheat ID: that servo reports\n"
    "  the error; --cut-short ID: that servo's replies lose their second half;\n"
    "  --mute-after N: nothing answers after N packets; --faults-after N: the other faults\n"
    "  start after N packets. --log: one line per event on stderr.\n"
    "  --backend spider: the servos and the IR sensor are the ODE King Spider of sims/bioloid\n"
    "  (the wall --wall-distance m ahead, default 1.0; ODE's --stepper, default quick); a\n"
    "  broadcast torque-on puts it back at its start in the pose of its goals. --clock real\n"
    "  (default) keeps the wall clock; --clock lockstep lets 0.1 s pass per SYNC_WRITE of goals.\n"
    "  The default backend, first-order, moves each servo straight to its goal.\n";

namespace {

bool parseInt(const std::string& s, long lo, long hi, long& out) {
  long v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size() || v < lo || v > hi)
    return false;
  out = v;
  return true;
}

bool parseIds(const std::string& s, std::vector<int>& out) {
  std::stringstream list(s);
  std::string item;
  out.clear();
  while (std::getline(list, item, ',')) {
    const auto dash = item.find('-');
    long a = 0, b = 0;
    if (dash == std::string::npos) {
      if (!parseInt(item, 0, dynamixel::kMaxServoId, a)) return false;
      b = a;
    } else if (!parseInt(item.substr(0, dash), 0, dynamixel::kMaxServoId, a) ||
               !parseInt(item.substr(dash + 1), 0, dynamixel::kMaxServoId, b) || b < a) {
      return false;
    }
    for (long id = a; id <= b; ++id) out.push_back(static_cast<int>(id));
  }
  return !out.empty();
}

}  // namespace

std::string parseProgramOptions(const std::vector<std::string>& args, ProgramOptions& out) {
  SimOptions& o = out.sim;
  Faults& f = o.faults;
  const long max_id = dynamixel::kMaxServoId;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& name = args[i];
    if (name == "--no-sensor") {
      o.sensor_id = -1;
      continue;
    }
    if (name == "--log") {
      out.log = true;
      continue;
    }
    auto value = [&](std::string& v) {
      if (i + 1 >= args.size()) return false;
      v = args[++i];
      return true;
    };
    std::string v;
    long n = 0;
    const bool known = name == "--ids" || name == "--servos" || name == "--sensor-id" ||
                       name == "--baud" || name == "--path-file" || name == "--ir-distance" ||
                       name == "--missing" || name == "--checksum-every" || name == "--late" ||
                       name == "--overload" || name == "--overheat" || name == "--cut-short" ||
                       name == "--mute-after" || name == "--faults-after" ||
                       name == "--backend" || name == "--clock" || name == "--wall-distance" ||
                       name == "--stepper";
    if (!known) return "unknown option '" + name + "'";
    if (!value(v)) return "option " + name + " needs a value";
    auto bad = [&](const std::string& what) {
      return name + " needs " + what + ", not '" + v + "'";
    };
    if (name == "--ids") {
      if (!parseIds(v, o.ids)) return bad("ids 0..253 and ranges such as 1-18,20");
    } else if (name == "--servos") {
      if (!parseInt(v, 1, max_id, n)) return bad("a number of servos from 1 to 253");
      o.ids.clear();
      for (int id = 1; id <= n; ++id) o.ids.push_back(id);
    } else if (name == "--sensor-id") {
      if (!parseInt(v, 0, max_id, n)) return bad("an id from 0 to 253");
      o.sensor_id = static_cast<int>(n);
    } else if (name == "--baud") {
      if (!parseInt(v, dynamixel::kMinBaud, dynamixel::kMaxBaud, n))
        return bad("a baud rate from 57600 to 1000000");
      o.baud = static_cast<int>(n);
    } else if (name == "--path-file") {
      if (v.empty()) return "--path-file needs a file name";
      out.path_file = v;
    } else if (name == "--ir-distance") {
      char* end = nullptr;
      const double d = std::strtod(v.c_str(), &end);
      if (*end != '\0' || !(d > 0) || !std::isfinite(d)) return bad("a distance in metres > 0");
      o.ir = {d, d, d};
    } else if (name == "--missing") {
      if (!parseIds(v, f.missing)) return bad("ids 0..253 and ranges");
    } else if (name == "--checksum-every") {
      if (!parseInt(v, 1, 1000000, n)) return bad("a whole number >= 1");
      f.checksum_every = static_cast<int>(n);
    } else if (name == "--late") {
      if (!parseInt(v, 0, 60000, n)) return bad("milliseconds from 0 to 60000");
      f.late_ms = static_cast<int>(n);
    } else if (name == "--overload" || name == "--overheat" || name == "--cut-short") {
      if (!parseInt(v, 0, max_id, n)) return bad("an id from 0 to 253");
      (name == "--overload"   ? f.overload_id
       : name == "--overheat" ? f.overheat_id
                              : f.cut_short_id) = static_cast<int>(n);
    } else if (name == "--faults-after") {
      if (!parseInt(v, 0, 1L << 40, n)) return bad("a number of packets >= 0");
      f.faults_after = n;
    } else if (name == "--backend") {
      if (v != "first-order" && v != "spider") return bad("first-order or spider");
      out.backend = v;
    } else if (name == "--clock") {
      if (v != "real" && v != "lockstep") return bad("real or lockstep");
      out.lockstep = v == "lockstep";
    } else if (name == "--stepper") {
      if (v != "quick" && v != "exact") return bad("quick or exact");
      out.quick_step = v == "quick";
    } else if (name == "--wall-distance") {
      char* end = nullptr;
      const double d = std::strtod(v.c_str(), &end);
      if (*end != '\0' || !(d >= 0.05) || !(d < 1.5)) return bad("metres from 0.05 to below 1.5");
      out.wall_distance = d;
    } else if (name == "--mute-after") {
      if (!parseInt(v, 0, 1L << 40, n)) return bad("a number of packets >= 0");
      f.mute_after = n;
    }
  }
  if (o.ids.empty())
    for (int id = 1; id <= 18; ++id) o.ids.push_back(id);
  if (out.backend != "spider") {
    for (const char* only : {"--clock", "--wall-distance", "--stepper"})
      if (std::find(args.begin(), args.end(), only) != args.end())
        return std::string(only) + " is for --backend spider";
  } else {
    if (std::find(args.begin(), args.end(), "--ir-distance") != args.end())
      return "--ir-distance is the first-order backend's; the spider's IR reads its wall "
             "(--wall-distance)";
    for (int id : o.ids)
      if (id < 1 || id > 18)
        return "--backend spider has the King Spider's servos 1..18, not " + std::to_string(id);
  }
  for (int id : o.ids)
    if (id == o.sensor_id)
      return "servo id " + std::to_string(id) + " is also the sensor's id (--sensor-id)";
  return {};
}

}  // namespace skygraph::busim
