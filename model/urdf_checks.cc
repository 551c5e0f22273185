#include <bipedgen/model/urdf_checks.h>

#include <console_bridge/console.h>
#include <fmt/format.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <map>
#include <mutex>
#include <string_view>
#include <vector>

#include <bipedgen/model/input_text.h>
#include <bipedgen/model/loader_support.h>

namespace bipedgen::model::loader {
namespace {

// Collects urdfdom's error messages instead of printing them. Never destroyed, because
// console_bridge keeps a pointer to the last handler as its "previous" one.
class CaptureHandler final : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors_.push_back(text);
  }
  std::vector<std::string> errors_;
};

// console_bridge's handler and level are process-wide: one parse at a time swaps them.
urdf::ModelInterfaceSharedPtr ParseUrdf(const std::string& xml, std::vector<std::string>* errors) {
  static std::mutex mutex;
  static CaptureHandler* const handler = new CaptureHandler;
  const std::lock_guard<std::mutex> lock(mutex);

  struct Restore {
    console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
    console_bridge::LogLevel level = console_bridge::getLogLevel();
    ~Restore() {
      console_bridge::useOutputHandler(previous);
      console_bridge::setLogLevel(level);
    }
  } restore;
  handler->errors_.clear();
  console_bridge::useOutputHandler(handler);
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_ERROR);
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  *errors = std::move(handler->errors_);
  handler->errors_.clear();
  return model;
}


// "<name>:<line>:<column> (byte <n>)" for the byte at text[i].
std::string TextWhere(std::string_view text, std::size_t i, const std::string& name) {
  const std::size_t line = 1 + std::count(text.begin(), text.begin() + i, '\n');
  const std::size_t line_start = text.rfind('\n', i == 0 ? 0 : i - 1);
  const std::size_t column = line_start == std::string_view::npos || i == 0 ? i + 1 : i - line_start;
  return fmt::format("{}:{}:{} (byte {})", name, line, column, i + 1);
}

// XML text is UTF-8 unless it says otherwise, and TinyXml (urdfdom's parser)
// steps over a character by the length its first byte announces: a URDF that
// ends in the middle of a character (a file cut off, or in another encoding)
// makes it read past the end of the text (AddressSanitizer, fuzz/). So the
// text is checked to be UTF-8, without NUL bytes, before any XML parser sees it.
void CheckUtf8Text(std::string_view text, const std::string& urdf_name) {
  for (std::size_t i = 0; i < text.size();) {
    if (const std::size_t n = Utf8CharLength(text, i); n > 0) {
      i += n;
      continue;
    }
    const unsigned char lead = static_cast<unsigned char>(text[i]);
    const std::size_t more = Utf8LeadLength(lead);
    Fail(TextWhere(text, i, urdf_name), "not UTF-8 text", "a URDF in UTF-8, the encoding of XML, without NUL bytes",
         lead == 0 ? "a NUL byte"
                   : fmt::format("byte 0x{:02X}{}", lead,
                                 more > 0 && i + more > text.size() ? ", a character cut off by the end of the file"
                                                                    : ""),
         "save the URDF as UTF-8 text; a file that was cut off ends in a partial character");
  }
}

// TinyXml (urdfdom's parser) parses nested elements by recursion: 10,000
// levels take seconds, 50,000 overflow the stack. A URDF nests five deep.
constexpr int kMaxXmlDepth = 256;

// Before any XML parser sees the text: the elements' nesting depth, bounded;
// no document type declaration (its entities can expand a few lines to
// gigabytes, the "billion laughs"); no xacro, which urdfdom cannot expand.
// Comments, CDATA sections, processing instructions and quoted attribute
// values are skipped; what cannot be scanned (an unterminated tag) is left
// for the parser to report.
void CheckXmlStructure(std::string_view xml, const std::string& urdf_name) {
  const auto starts = [&](std::size_t at, std::string_view s) { return xml.substr(at, s.size()) == s; };
  const auto xacro = [&](std::size_t at, const std::string& got) {
    Fail(TextWhere(xml, at, urdf_name), "unexpanded xacro", "a plain URDF", got,
         "the file is a xacro template: expand it with xacro first (xacro robot.urdf.xacro > robot.urdf)");
  };
  int depth = 0;
  for (std::size_t i = xml.find('<'); i != std::string_view::npos; i = xml.find('<', i)) {
    std::string_view end_mark;
    if (starts(i, "<!--")) end_mark = "-->";
    else if (starts(i, "<![CDATA[")) end_mark = "]]>";
    else if (starts(i, "<?")) end_mark = "?>";
    if (!end_mark.empty()) {
      const std::size_t end = xml.find(end_mark, i + 2);
      if (end == std::string_view::npos) return;
      i = end + end_mark.size();
      continue;
    }
    if (starts(i, "<!"))
      Fail(TextWhere(xml, i, urdf_name), "document type declaration in the URDF",
           "a URDF without <!DOCTYPE> or <!ENTITY> declarations", QuoteForMessage(xml.substr(i, 40), 20),
           "entities expand inside the parser (a few lines can expand to gigabytes); write their values out");
    const bool closing = starts(i, "</");
    const std::size_t name_begin = i + (closing ? 2 : 1);
    const std::size_t name_end = std::min(xml.find_first_of(" \t\r\n/>", name_begin), xml.size());
    const std::string_view name = xml.substr(name_begin, name_end - name_begin);
    if (name.starts_with("xacro:")) xacro(i, fmt::format("a <{}> element", EscapeForMessage(name, 40)));
    // To the tag's end, over quoted attribute values (which may hold '>').
    std::size_t k = name_end;
    for (char quote = 0; k < xml.size(); ++k) {
      const char c = xml[k];
      if (quote) {
        if (c == quote) quote = 0;
      } else if (c == '"' || c == '\'') {
        quote = c;
      } else if (c == '>') {
        break;
      }
    }
    if (k >= xml.size()) return;
    if (!closing && xml.substr(name_end, k - name_end).find("xmlns:xacro") != std::string_view::npos)
      xacro(i, "the xmlns:xacro namespace");
    if (closing) {
      --depth;
    } else if (xml[k - 1] != '/' && ++depth > kMaxXmlDepth) {
      Fail(TextWhere(xml, i, urdf_name), "XML nested too deeply",
           fmt::format("elements nested at most {} deep (a URDF nests five)", kMaxXmlDepth),
           fmt::format("a <{}> element at depth {}", EscapeForMessage(name, 40), depth),
           "the file is not a URDF, or was generated wrongly");
    }
    i = k + 1;
  }
}

// urdfdom links each joint's parent link to its child with a shared pointer and
// never checks that the joints form a tree: a link with two parent joints is
// kept with one of them, and a loop of joints (a link its own parent, say)
// leaks every link of the loop, whether urdfdom then rejects the URDF for
// something else or returns it. So the joints are checked here first, read
// from the XML with TinyXml as urdfdom reads them (the first <parent link> and
// <child link> of each <joint> of the <robot>). Whatever cannot be read this
// way is left for urdfdom to report.
void CheckJointsFormATree(const std::string& xml, const std::string& urdf_name) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  const TiXmlElement* robot = doc.Error() ? nullptr : doc.FirstChildElement("robot");
  if (!robot) return;
  struct Edge {
    std::string joint, parent;
  };
  std::map<std::string, Edge> parent_of;  // child link -> its parent joint and link
  std::vector<std::string> children;      // in the file's order, for the first loop
  const auto link_of = [](const TiXmlElement& joint, const char* tag) -> const char* {
    const TiXmlElement* e = joint.FirstChildElement(tag);
    return e ? e->Attribute("link") : nullptr;
  };
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j;
       j = j->NextSiblingElement("joint")) {
    const char* name = j->Attribute("name");
    const char* parent = link_of(*j, "parent");
    const char* child = link_of(*j, "child");
    if (!name || !parent || !child) continue;
    const auto [it, inserted] = parent_of.emplace(child, Edge{name, parent});
    if (!inserted)
      Fail(urdf_name + ": link " + Quote(child), "link with two parent joints",
           "each link the child of one joint at most (a URDF is a tree)",
           fmt::format("the child of joints {} and {}", Quote(it->second.joint), Quote(name)),
           "remove one of the joints, or give it a link of its own");
    children.push_back(child);
  }
  // With one parent each, walking up from a link ends at a root, at a link an
  // earlier walk went through, or at a link of this walk: a loop. Each link is
  // walked through once.
  std::map<std::string, std::size_t> walked;  // link -> the walk that went through it
  for (std::size_t walk = 0; walk < children.size(); ++walk) {
    std::string at = children[walk];
    while (!walked.contains(at)) {
      walked.emplace(at, walk);
      const auto it = parent_of.find(at);
      if (it == parent_of.end()) break;
      at = it->second.parent;
    }
    if (walked.at(at) != walk || !parent_of.contains(at)) continue;
    // `at` is on the loop: go round it once for the message.
    std::string chain = Quote(at), joints;
    int count = 0;
    std::string link = at;
    do {
      const Edge& up = parent_of.at(link);
      joints = Quote(up.joint) + (count++ ? ", " : "") + joints;
      link = up.parent;
      chain = Quote(link) + " -> " + chain;
    } while (link != at);
    Fail(urdf_name + ": joint " + Quote(parent_of.at(at).joint), "joints form a loop",
         "a tree of links, none below itself",
         fmt::format("the links {} ({} {})", chain, count == 1 ? "joint" : "joints", joints),
         "a URDF is a tree from one root link; remove the joint that closes the loop");
  }
}

}  // namespace

// The URDF as urdfdom reads it, or an InputError naming `urdf_name`.
urdf::ModelInterfaceSharedPtr CheckedUrdf(const std::string& xml, const std::string& urdf_name) {
  CheckUtf8Text(xml, urdf_name);
  CheckXmlStructure(xml, urdf_name);
  CheckJointsFormATree(xml, urdf_name);
  std::vector<std::string> errors;
  urdf::ModelInterfaceSharedPtr urdf = ParseUrdf(xml, &errors);
  std::string got;
  for (const std::string& e : errors) got += (got.empty() ? "" : "; ") + e;
  if (!urdf)
    Fail(urdf_name, "urdfdom rejected the URDF", "a valid URDF <robot>",
         got.empty() ? "a parse failure" : got,
         "check that the file is well-formed XML and that every joint names existing links");
  // urdfdom logs some bad values (a mass of "nan") and goes on with 0 in their place.
  if (!errors.empty())
    Fail(urdf_name, "urdfdom reported errors", "a URDF urdfdom reads without errors", got,
         "urdfdom replaces a value it cannot read by 0; fix the values it names");
  return urdf;
}

}  // namespace bipedgen::model::loader
