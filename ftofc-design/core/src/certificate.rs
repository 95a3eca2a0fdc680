//! Lyapunov certificates (placeholder, owned by the certificates work).
