// Downloads for the CLI: a model named by an http(s) address is fetched with libcurl, the way
// the web app fetches one, so `polylab run OP https://.../scan.ply` works like a link does.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace polylab {

/// True for "http://..." and "https://..." (and the older link form "url:http...").
bool is_url(const std::string& text);

/// The address without an old "url:" prefix.
std::string url_address(const std::string& text);

/// The file name an address ends in ("scan.ply" for https://host/a/scan.ply?x=1), decoded;
/// throws InputError when there is none to tell the format by.
std::string url_file_name(const std::string& address);

/// The bytes at an http(s) address (redirects followed). Throws IoError naming the address and
/// the reason: no connection, an HTTP status of 400 or more, or a body over `max_bytes`.
std::vector<uint8_t> fetch_url(const std::string& address, size_t max_bytes = size_t(4) << 30);

}  // namespace polylab
