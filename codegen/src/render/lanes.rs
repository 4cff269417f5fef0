//! SSE2 lane code as syn's syntax tree.
