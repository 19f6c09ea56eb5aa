#include "app/cli/bus_command.h"

#include <charconv>
#include <cstdio>
#include <numbers>

#include "drivers/dynamixel/bus.h"
#include "drivers/dynamixel/status_error.h"
#include "engine/file/problems.h"
#include "engine/run/runner.h"

namespace skygraph {

namespace dx = dynamixel;

namespace {

bool parseInt(const std::string& s, long lo, long hi, long& out) {
  long v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size() || v < lo || v > hi)
    return false;
  out = v;
  return true;
}

std::string fixed(double v, int digits) {
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

const char* const kRowFormat = "%4s  %-5s  %4s  %9s  %13s  %7s  %7s  %11s";

std::string row(const std::string& id, const std::string& model, const std::string& pos,
                const std::string& angle, const std::string& speed, const std::string& load,
                const std::string& voltage, const std::string& temperature) {
  char b[160];
  std::snprintf(b, sizeof b, kRowFormat, id.c_str(), model.c_str(), pos.c_str(), angle.c_str(),
                speed.c_str(), load.c_str(), voltage.c_str(), temperature.c_str());
  return b;
}

std::string stateLine(const dx::ServoState& s) {
  const double deg = dx::radiansFromPosition(s.position) * 180 / std::numbers::pi;
  return row(std::to_string(s.id), "AX-12", std::to_string(s.position), fixed(deg, 1),
             fixed(dx::radPerSecFromPresentSpeed(s.speed), 2),
             fixed(100 * dx::loadFromPresentLoad(s.load), 1) + "%",
             fixed(dx::voltsFromPresentVoltage(s.voltage), 1) + " V",
             std::to_string(s.temperature) + " C");
}

// The model number, also from a servo in alarm (its reply still carries it).
int readModel(dx::Bus& bus, std::uint8_t id) {
  try {
    return bus.readWord(id, dx::ax12::kModel);
  } catch (const dx::BusError& e) {
    if (e.kind() != dx::BusError::Kind::kServoAlarm || e.reply().params.size() != 2) throw;
    return e.reply().params[0] | (e.reply().params[1] << 8);
  }
}

}  // namespace

std::string parseBusArgs(const std::vector<std::string>& args, BusArgs& out) {
  std::vector<std::string> words;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.rfind("--", 0) != 0) {
      words.push_back(a);
      continue;
    }
    // --name=value or --name value, as the other commands take them.
    const auto eq = a.find('=');
    const std::string name = a.substr(0, eq);
    if (name != "--port" && name != "--baud" && name != "--timeout" && name != "--ids")
      return "unknown option '" + escapeControl(name) + "' for bus";
    if (eq == std::string::npos && i + 1 >= args.size()) return "option " + a + " needs a value";
    const std::string v = eq == std::string::npos ? args[++i] : a.substr(eq + 1);
    long n = 0;
    if (name == "--port") {
      if (v.empty()) return "--port needs a serial port, such as /dev/ttyUSB0";
      out.port = v;
    } else if (name == "--baud") {
      if (!parseInt(v, dx::kMinBaud, dx::kMaxBaud, n))
        return "--baud needs a baud rate from 57600 to 1000000, not '" + escapeControl(v) + "'";
      out.baud = static_cast<int>(n);
    } else if (name == "--timeout") {
      if (!parseInt(v, 1, 1000, n))
        return "--timeout needs milliseconds from 1 to 1000, not '" + escapeControl(v) + "'";
      out.timeout_ms = static_cast<int>(n);
    } else {
      const auto dash = v.find('-');
      long lo = 0, hi = 0;
      if (dash == std::string::npos || !parseInt(v.substr(0, dash), 0, dx::kMaxServoId, lo) ||
          !parseInt(v.substr(dash + 1), 0, dx::kMaxServoId, hi) || hi < lo)
        return "--ids needs FIRST-LAST within 0-253, not '" + escapeControl(v) + "'";
      out.first_id = static_cast<int>(lo);
      out.last_id = static_cast<int>(hi);
    }
  }
  if (words == std::vector<std::string>{"scan"}) {
    out.action = BusArgs::Action::kScan;
  } else if (words == std::vector<std::string>{"torque", "off"}) {
    out.action = BusArgs::Action::kTorqueOff;
  } else if (!words.empty() && words[0] == "torque") {
    return "bus torque takes 'off' (torque goes on when a graph sends its first goals)";
  } else {
    return words.empty()
               ? "bus needs 'scan' or 'torque off'"
               : "bus needs 'scan' or 'torque off', not '" + escapeControl(words[0]) + "'";
  }
  if (out.port.empty()) return "bus needs --port PORT (the serial port, such as /dev/ttyUSB0)";
  return {};
}

int runBus(const BusArgs& a, std::ostream& out, std::ostream& err) {
  dx::BusOptions o;
  o.timeout_ms = a.timeout_ms;
  std::unique_ptr<dx::Bus> bus;
  try {
    bus = std::make_unique<dx::Bus>(a.port, a.baud, o);
  } catch (const dx::SerialError& e) {
    err << "skygraph-run: bus: " << e.what() << "\n";
    return kExitBadInput;
  }
  try {
    if (a.action == BusArgs::Action::kTorqueOff) {
      bus->torqueOffAll();
      out << "torque off sent to every servo on " << a.port << " (broadcast, id 254)\n";
      return kExitOk;
    }
    const auto ids = bus->scan(static_cast<std::uint8_t>(a.first_id),
                               static_cast<std::uint8_t>(a.last_id), a.timeout_ms);
    if (ids.empty()) {
      err << "skygraph-run: bus: no servo answered on " << a.port << " at " << a.baud
          << " baud (ids " << a.first_id << "-" << a.last_id << ", " << a.timeout_ms
          << " ms each): check the power, the cable and the baud rate\n";
      return kExitRunFailed;
    }
    out << a.port << " at " << a.baud << " baud: " << ids.size()
        << (ids.size() == 1 ? " device\n" : " devices\n");
    out << row("id", "model", "pos", "angle/deg", "speed/(rad/s)", "load", "voltage", "temperature")
        << "\n";
    int failed = 0;
    for (std::uint8_t id : ids) {
      try {
        const int model = readModel(*bus, id);
        if (model == dx::axs1::kModelNumber) {
          const dx::IrReading ir = bus->readIr(id);
          char b[96];
          std::snprintf(b, sizeof b, "%4d  AX-S1  IR left %d, center %d, right %d (0-255)", id,
                        ir.left, ir.center, ir.right);
          out << b << "\n";
          continue;
        }
        if (model != dx::ax12::kModelNumber)
          out << "  (id " << int(id) << ": model number " << model << ", read as an AX-12 below)\n";
        const dx::ServoState s = bus->readState(id);
        out << stateLine(s) << "\n";
        if (s.error) out << "      " << dx::describeStatusError(id, s.error) << "\n";
      } catch (const dx::BusError& e) {
        out << "      " << e.what() << "\n";
        ++failed;
      }
    }
    out << "torque is off on every servo (the driver turns it off when it closes the port)\n";
    return failed ? kExitRunFailed : kExitOk;
  } catch (const dx::BusError& e) {
    err << "skygraph-run: bus: " << e.what() << "\n";
    return kExitRunFailed;
  }
}

}  // namespace skygraph
