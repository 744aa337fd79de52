// The bearer token of the writing endpoints: random, kept beside the store in a file only its owner can
// read (mode 0600), so that whoever may read the store's directory listing still cannot write.
#pragma once

#include <string>

namespace fsidoe::web {

// STORE.token beside the store.
std::string token_path(const std::string& db);

// The token in token_path(db), created (64 hex digits from /dev/urandom, mode 0600) when there is none.
// Throws std::runtime_error naming the file when it cannot be created or read, or when group or others
// may read it.
std::string load_or_create_token(const std::string& db);

// Whether an Authorization header value is "Bearer " + token (compared in constant time).
bool bearer_matches(const std::string& authorization, const std::string& token);

}  // namespace fsidoe::web
