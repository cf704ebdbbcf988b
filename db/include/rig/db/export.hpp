#pragma once
// Trial export for spreadsheet users: RFC 4180, units in column names, ISO 8601
// timestamps, a metadata file.
//
// Two files, both RFC 4180 (rig/common/csv.hpp):
//  - FILE: one rectangular table, one row per force sample, header
//      t_s,displacement_mm,force_n,phase,wall_time_iso8601,travel_mm,stable,overload,net,seq,mono_ns
//    so Excel/LibreOffice/pandas/R open it without options. t_s is from the contact
//    (t0), displacement_mm the depth below the contact point (common::align's rule),
//    phase the trial stage at that instant ("" before the first stage event).
//  - the metadata block as a separate key,value table next to it: FILE with its ".csv"
//    replaced by ".meta.csv" (FILE.meta.csv if FILE does not end in .csv) - the trial,
//    specimen, method, results and units. A leading "# key,value" block was rejected
//    because it breaks the column detection of spreadsheets and pandas; for the same
//    reason the samples streamed to a pipe (`rig export --csv -`) carry no metadata, which
//    goes to a file of its own (--meta FILE) or is left out.
#include <ostream>
#include <string>

#include "rig/db/store.hpp"

namespace rig::db {

struct ExportPaths {
  std::string data_csv;
  std::string meta_csv;
  std::size_t rows = 0;
};

struct ExportOptions {
  bool force = false;    // replace existing files (rig export --force)
  std::string meta_csv{};  // the metadata file (rig export --meta); "" = meta_path_for(data file)
};

std::string meta_path_for(const std::string& data_csv);
// Writes both files into an existing folder and records "export.written" in the audit log (unless the database is read-only). Text fields starting with = + - @ TAB
// CR get a leading ' (common::csv_text); numbers are written as numbers. Each file is
// written to a temporary file beside it, fsync'ed and renamed into place. Refused
// (std::runtime_error naming the file, nothing written): a destination that is the
// database or its journal, a symbolic link, anything but a regular file, an existing file
// without options.force, a folder that does not exist (it is not created: a mistyped folder
// must not succeed somewhere else). I/O errors throw std::runtime_error naming the file.
ExportPaths export_trial_csv(Store& store, Id trial, const std::string& data_csv, const ExportOptions& options = {});

// The samples to `data` (`rig export --csv -`: standard output, for a pipe), the same table
// as the data file; the metadata to options.meta_csv with the same checks, or nowhere if it
// is "" (ExportPaths::meta_csv is then empty, data_csv is "-"). Audited like the files.
ExportPaths export_trial_csv(Store& store, Id trial, std::ostream& data, const ExportOptions& options = {});

}  // namespace rig::db
