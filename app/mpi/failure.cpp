// A failure on some rank, carried to rank 0 with its type and its exact message
// (app/mpi/protocol.hpp).

#include <string>

#include "bridgepound/core/error.hpp"
#include "protocol.hpp"

namespace bridgepound::cli::mpi {

namespace {

/// NumericalError appends " (at t = T s)" to its message; the message without it.
std::string numerical_base(const NumericalError& e) {
  const std::string what = e.what(), tail = " (at t = " + std::to_string(e.time_s()) + " s)";
  return what.size() >= tail.size() && what.compare(what.size() - tail.size(), tail.size(), tail) == 0
             ? what.substr(0, what.size() - tail.size())
             : what;
}

}  // namespace

void put_failure(Writer& w, const Failure& f) {
  w.put<std::uint8_t>(static_cast<std::uint8_t>(f.kind));
  if (f.kind == Kind::kNone) return;
  w.put<std::uint8_t>(f.before_cases);
  w.put<std::uint64_t>(f.index);
  try {
    std::rethrow_exception(f.error);
  } catch (const InputError& e) {
    const auto& i = e.info();
    w.put(i.file), w.put<std::int64_t>(i.line), w.put(i.key), w.put(i.value), w.put(i.expected);
  } catch (const NumericalError& e) {
    w.put(numerical_base(e)), w.put<double>(e.time_s());
  } catch (const std::exception& e) {
    w.put(std::string(e.what()));
  } catch (...) {
    w.put(std::string("an unknown exception"));
  }
}

Failure get_failure(Reader& r) {
  Failure f;
  f.kind = static_cast<Kind>(r.get<std::uint8_t>());
  if (f.kind == Kind::kNone) return f;
  f.before_cases = r.get<std::uint8_t>() != 0;
  f.index = r.get<std::uint64_t>();
  if (f.kind == Kind::kInput) {
    InputErrorInfo i;
    i.file = r.str(), i.line = static_cast<long>(r.get<std::int64_t>()), i.key = r.str(), i.value = r.str(),
    i.expected = r.str();
    f.error = std::make_exception_ptr(InputError(std::move(i)));
  } else if (f.kind == Kind::kNumerical) {
    const std::string what = r.str();
    f.error = std::make_exception_ptr(NumericalError(what, r.get<double>()));
  } else {
    f.error = std::make_exception_ptr(std::runtime_error(r.str()));
  }
  return f;
}

Failure failure_of(std::exception_ptr e, bool before_cases, std::uint64_t index) {
  Failure f;
  f.error = e;
  f.before_cases = before_cases;
  f.index = index;
  try {
    std::rethrow_exception(e);
  } catch (const InputError&) {
    f.kind = Kind::kInput;
  } catch (const NumericalError&) {
    f.kind = Kind::kNumerical;
  } catch (...) {
    f.kind = Kind::kOther;
  }
  return f;
}

}  // namespace bridgepound::cli::mpi
