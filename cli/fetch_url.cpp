#include "cli/fetch_url.h"

#include <curl/curl.h>

#include <cctype>
#include <memory>

#include "core/error.h"

namespace polylab {

bool is_url(const std::string& text) {
  const std::string a = url_address(text);
  return a.rfind("http://", 0) == 0 || a.rfind("https://", 0) == 0;
}

std::string url_address(const std::string& text) {
  return text.rfind("url:", 0) == 0 ? text.substr(4) : text;
}

std::string url_file_name(const std::string& address) {
  std::string path = address.substr(0, address.find_first_of("?#"));
  const size_t scheme = path.find("://");
  const size_t slash = path.find('/', scheme == std::string::npos ? 0 : scheme + 3);
  std::string name = slash == std::string::npos ? "" : path.substr(path.find_last_of('/') + 1);
  std::string decoded;
  for (size_t i = 0; i < name.size(); ++i) {
    if (name[i] == '%' && i + 2 < name.size() && std::isxdigit(uint8_t(name[i + 1])) &&
        std::isxdigit(uint8_t(name[i + 2]))) {
      decoded += char(std::stoi(name.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      decoded += name[i];
    }
  }
  if (decoded.find('.') == std::string::npos)
    throw InputError("the address '" + address.substr(0, 200) +
                     "' does not end in a file name with an extension (such as scan.ply), which "
                     "tells its format");
  return decoded;
}

namespace {

struct Download {
  std::vector<uint8_t> bytes;
  size_t max_bytes = 0;
  bool too_large = false;
};

size_t append(char* data, size_t size, size_t count, void* user) {
  auto* d = static_cast<Download*>(user);
  const size_t n = size * count;
  if (d->bytes.size() + n > d->max_bytes) {
    d->too_large = true;
    return 0;  // stops the transfer
  }
  d->bytes.insert(d->bytes.end(), data, data + n);
  return n;
}

}  // namespace

std::vector<uint8_t> fetch_url(const std::string& address, size_t max_bytes) {
  const std::unique_ptr<CURL, void (*)(CURL*)> curl(curl_easy_init(), curl_easy_cleanup);
  if (!curl) throw IoError("cannot fetch " + address + ": libcurl could not start");
  Download download;
  download.max_bytes = max_bytes;
  char error[CURL_ERROR_SIZE] = "";
  curl_easy_setopt(curl.get(), CURLOPT_URL, address.c_str());
  curl_easy_setopt(curl.get(), CURLOPT_FOLLOWLOCATION, 1L);
  curl_easy_setopt(curl.get(), CURLOPT_MAXREDIRS, 10L);
  curl_easy_setopt(curl.get(), CURLOPT_PROTOCOLS_STR, "http,https");
  curl_easy_setopt(curl.get(), CURLOPT_REDIR_PROTOCOLS_STR, "http,https");
  curl_easy_setopt(curl.get(), CURLOPT_CONNECTTIMEOUT, 30L);
  curl_easy_setopt(curl.get(), CURLOPT_WRITEFUNCTION, append);
  curl_easy_setopt(curl.get(), CURLOPT_WRITEDATA, &download);
  curl_easy_setopt(curl.get(), CURLOPT_ERRORBUFFER, error);
  curl_easy_setopt(curl.get(), CURLOPT_USERAGENT, "polylab");
  const CURLcode code = curl_easy_perform(curl.get());
  if (download.too_large)
    throw IoError("cannot fetch " + address + ": it is larger than " +
                  std::to_string(max_bytes >> 20) + " MB");
  if (code != CURLE_OK)
    throw IoError("cannot fetch " + address + ": " +
                  (error[0] ? std::string(error) : curl_easy_strerror(code)));
  long status = 0;
  curl_easy_getinfo(curl.get(), CURLINFO_RESPONSE_CODE, &status);
  if (status >= 400) throw IoError("cannot fetch " + address + ": HTTP " + std::to_string(status));
  return std::move(download.bytes);
}

}  // namespace polylab
