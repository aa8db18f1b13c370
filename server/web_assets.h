// The dashboard's files (server/web/), embedded in the binary at build time
// by server/web/embed.cmake, so the server ships no separate web root.
#ifndef ROBOEMU_SERVER_WEB_ASSETS_H_
#define ROBOEMU_SERVER_WEB_ASSETS_H_

#include <cstddef>

#include "absl/types/span.h"

namespace roboemu::server {

struct WebAsset {
  // URL path: "/" + the file's path under server/web/ ("/vendor/uplot/...").
  const char* path;
  // Content-Type header value, from the file's extension.
  const char* content_type;
  const unsigned char* data;
  size_t size;
};

// Returns every embedded file; the storage is static and immutable.
absl::Span<const WebAsset> WebAssets();

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_WEB_ASSETS_H_
