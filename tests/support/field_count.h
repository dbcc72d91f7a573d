#pragma once

// The number of fields of an aggregate, found by brace-initialising it with ever more
// arguments of a type that converts to anything. Round-trip tests assert it, so that a
// field added to a struct without file support (and without a fixture value) fails the
// build of the tests until both are added.

#include <cstddef>
#include <utility>

namespace needlelab::testing {

struct AnyField {
  template <class T>
  operator T() const;  // declared only: used in unevaluated contexts
};

template <class T, class... Args>
constexpr std::size_t fieldCount() {
  if constexpr (requires { T{std::declval<Args>()..., AnyField{}}; }) {
    return fieldCount<T, Args..., AnyField>();
  } else {
    return sizeof...(Args);
  }
}

}  // namespace needlelab::testing
