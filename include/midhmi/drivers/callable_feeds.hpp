#pragma once
// The callable forms of a streaming parser's feed() and finish(), shared by
// the parsers whose output goes to a one-kind Sink (the armband stream
// decoder, the LP-BUS parser, the verifier of authenticated links): a
// callable is wrapped in the parser's own Adapter (a Sink that calls it) and
// the Sink form is called, so both forms behave the same.
#include <concepts>
#include <cstdint>
#include <span>

namespace midhmi::drivers {

/// Base of a streaming parser `Parser` (CRTP) with feed(bytes, Sink&) and
/// finish(Sink&): adds feed(bytes, f) and finish(f) for a callable `f` of `const Out&`.
/// `Parser` names `Parser::Sink` and `Parser::Adapter<F>` (a Sink calling an `F&`)
/// and brings these into scope with using-declarations.
template <class Parser, class Out>
class CallableFeeds {
 public:
  /// As feed(bytes, Sink&), with a callable.
  template <std::invocable<const Out&> F>
  void feed(std::span<const std::uint8_t> bytes, F&& f) {
    typename Parser::template Adapter<F> a{f};
    parser().feed(bytes, static_cast<typename Parser::Sink&>(a));
  }
  /// As finish(Sink&), with a callable.
  template <std::invocable<const Out&> F>
  void finish(F&& f) {
    typename Parser::template Adapter<F> a{f};
    parser().finish(static_cast<typename Parser::Sink&>(a));
  }

 private:
  Parser& parser() noexcept { return static_cast<Parser&>(*this); }
};

}  // namespace midhmi::drivers
