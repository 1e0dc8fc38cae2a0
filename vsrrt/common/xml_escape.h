#pragma once
// Escaping text for XML and HTML (MJCF models, SVG charts, the run report).

#include <string>

namespace vsrrt {

/// `text` with & < > " ' replaced by their entities (&amp; &lt; &gt; &quot; &#39;), safe inside XML and
/// HTML element text and quoted attribute values.
std::string EscapeXml(const std::string& text);

}  // namespace vsrrt
