//! modelDescription.xml: generated from `eelswimmer::fmu::variables`, and read back.
