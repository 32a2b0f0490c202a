"""The trusted base shared by producer and checker: balls, three-valued truth, the certificate schema, vocabularies."""
