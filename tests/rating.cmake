# ISO 6336-2/-3 rating: ISO/TR 6336-30 Example 1 factor by factor, the
# [rating] section, rating.json and rating.csv.
gd_add_test(test_rating LIBS PkgConfig::CJSON)
