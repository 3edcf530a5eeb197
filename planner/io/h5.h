#pragma once
// A thin RAII layer over the HDF5 C API: files, groups, numeric datasets (chunked and compressed
// when large), scalar and string attributes. Errors throw std::runtime_error naming the file and
// the object; HDF5's own error printing is switched off.

#include <cstdint>
#include <string>
#include <vector>

#include <hdf5.h>

namespace rcap::h5 {

/// Owns one HDF5 identifier and closes it with the matching H5*close.
class Handle {
 public:
  Handle() = default;
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { Reset(); }
  void Reset();
  /// Gives up ownership without closing.
  hid_t Release() {
    const hid_t id = id_;
    id_ = -1;
    return id;
  }
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  hid_t id_ = -1;
  herr_t (*close_)(hid_t) = nullptr;
};

/// A node (file or group) that datasets, groups and attributes hang off, with the file's path
/// for messages.
class Node {
 public:
  Node(Handle h, std::string file, std::string path) : h_(std::move(h)), file_(std::move(file)), path_(std::move(path)) {}
  hid_t id() const { return h_.get(); }
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }

  Node CreateGroup(const std::string& name) const;
  Node OpenGroup(const std::string& name) const;
  bool Has(const std::string& name) const;
  /// Unlinks a child (group or dataset) of this node.
  void Remove(const std::string& name) const;
  std::vector<std::string> Children() const;

  /// Datasets of shape {rows} or {rows, cols}; chunked + deflate when larger than 1024 elements.
  void Write(const std::string& name, const std::vector<double>& data, std::vector<hsize_t> dims) const;
  void Write(const std::string& name, const std::vector<std::int64_t>& data, std::vector<hsize_t> dims) const;
  void Write(const std::string& name, const std::vector<std::uint8_t>& data, std::vector<hsize_t> dims) const;
  /// Reads a dataset (converting to the requested type); `dims` receives its shape.
  std::vector<double> ReadDoubles(const std::string& name, std::vector<hsize_t>* dims = nullptr) const;
  std::vector<std::int64_t> ReadInts(const std::string& name, std::vector<hsize_t>* dims = nullptr) const;
  /// A scalar fixed-length UTF-8 string dataset, for texts too long for an attribute (64 KiB).
  void WriteString(const std::string& name, const std::string& text) const;
  std::string ReadString(const std::string& name) const;

  /// 1-D datasets that grow: created empty (chunked, compressed), appended to, cut back.
  void CreateExtendable(const std::string& name, hid_t type, hsize_t chunk = 4096) const;
  void Append(const std::string& name, const std::vector<double>& data) const;
  void Append(const std::string& name, const std::vector<std::int64_t>& data) const;
  void Append(const std::string& name, const std::vector<std::uint8_t>& data) const;
  hsize_t Length(const std::string& name) const;
  void Truncate(const std::string& name, hsize_t length) const;

  /// Attributes; setting an existing one replaces it.
  void SetAttr(const std::string& name, const std::string& value) const;
  void SetAttr(const std::string& name, double value) const;
  void SetAttr(const std::string& name, std::int64_t value) const;
  bool HasAttr(const std::string& name) const;
  void RemoveAttr(const std::string& name) const;
  std::string StringAttr(const std::string& name) const;
  double DoubleAttr(const std::string& name) const;
  std::int64_t IntAttr(const std::string& name) const;

  [[noreturn]] void Fail(const std::string& what) const;

  /// Flushes everything to disk (throws when a write fails, e.g. on a full disk).
  void Flush() const;
  /// Flushes and closes a file node, checking both: a file is complete only when this returned.
  /// Every group or dataset opened from it must be closed before.
  void CloseFile();

 private:
  template <typename T>
  void WriteTyped(const std::string& name, const std::vector<T>& data, std::vector<hsize_t> dims, hid_t type) const;
  template <typename T>
  void AppendTyped(const std::string& name, const std::vector<T>& data, hid_t type) const;
  template <typename T>
  std::vector<T> ReadTyped(const std::string& name, std::vector<hsize_t>* dims, hid_t type) const;

  Handle h_;
  std::string file_;
  std::string path_;
};

/// Creates (truncating) an HDF5 file.
Node CreateFile(const std::string& path);
/// Opens an existing HDF5 file read-only (or for writing); throws "<path>: not an HDF5 file" etc.
Node OpenFile(const std::string& path, bool writable = false);

}  // namespace rcap::h5
