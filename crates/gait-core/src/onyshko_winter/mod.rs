//! Onyshko & Winter (1980).
