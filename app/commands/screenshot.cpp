#include <memory>

#include "command.h"

namespace needlelab::cli {

namespace {

struct ScreenshotOptions {
  std::string phantom, session, out, steps = "0", size = "1500x950", entry;
};

int runScreenshotCommand(const ScreenshotOptions& o, CommandContext& ctx) {
  if (!ctx.hooks.screenshot) throw UsageError("this build has no window to render");
  if (o.phantom.empty() == o.session.empty()) {
    throw UsageError("screenshot: give exactly one of --phantom, --session");
  }
  checkOutputFileOption("--out", o.out, {".png"}, {{"--phantom", o.phantom}, {"--session", o.session}});
  ScreenshotRequest r;
  r.phantom = o.phantom;
  r.session = o.session;
  r.out = o.out;
  if (!o.entry.empty() && !parseEntryMode(o.entry)) {
    throw UsageError("--entry: unknown entry '" + o.entry + "' (accepted: free, hole)");
  }
  r.entry = o.entry;
  r.steps = integerOption("--steps", o.steps, 0);
  const std::size_t x = o.size.find('x');
  if (x == std::string::npos) throw UsageError("--size: '" + o.size + "' is not WIDTHxHEIGHT");
  r.width = integerOption("--size", o.size.substr(0, x), 200);
  r.height = integerOption("--size", o.size.substr(x + 1), 200);
  return ctx.hooks.screenshot(r);
}

}  // namespace

void defineScreenshot(CLI::App& app, CommandContext& ctx) {
  auto* sub = app.add_subcommand(
      "screenshot", "Render the main window offscreen to a PNG, after N controller steps on the "
                    "selected target.");
  auto o = std::make_shared<ScreenshotOptions>();
  sub->add_option("--phantom", o->phantom, "phantom to open")->type_name("FILE");
  sub->add_option("--session", o->session, "session to open")->type_name("FILE");
  addEntryOption(*sub, o->entry);
  sub->add_option("--out", o->out, "the PNG to write")->type_name("FILE.png")->required();
  sub->add_option("--steps", o->steps, "controller steps before the picture")
      ->type_name("N")
      ->default_str("0");
  sub->add_option("--size", o->size, "window size in pixels")
      ->type_name("WxH")
      ->default_str("1500x950");
  sub->callback([o, &ctx] { ctx.status = runScreenshotCommand(*o, ctx); });
}

}  // namespace needlelab::cli
