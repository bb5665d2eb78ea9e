pub mod info;
pub mod package;
