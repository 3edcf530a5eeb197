#include "planner/io/h5.h"

#include <stdexcept>

namespace rcap::h5 {
namespace {

void Quiet() {
  static const bool once = [] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)once;
}

herr_t CollectName(hid_t, const char* name, const H5L_info_t*, void* out) {
  static_cast<std::vector<std::string>*>(out)->emplace_back(name);
  return 0;
}

}  // namespace

Handle& Handle::operator=(Handle&& o) noexcept {
  if (this != &o) {
    Reset();
    id_ = o.id_;
    close_ = o.close_;
    o.id_ = -1;
  }
  return *this;
}

void Handle::Reset() {
  if (id_ >= 0 && close_) close_(id_);
  id_ = -1;
}

void Node::Fail(const std::string& what) const { throw std::runtime_error(file_ + ": " + path_ + ": " + what); }

void Node::Flush() const {
  if (H5Fflush(id(), H5F_SCOPE_LOCAL) < 0) Fail("cannot write to the file (is the disk full?)");
}

void Node::CloseFile() {
  if (H5Fget_obj_count(id(), H5F_OBJ_ALL | H5F_OBJ_LOCAL) != 1) {
    throw std::logic_error(file_ + ": CloseFile with groups or datasets still open");
  }
  Flush();
  if (H5Fclose(h_.Release()) < 0) throw std::runtime_error(file_ + ": cannot close the file (is the disk full?)");
}

Node Node::CreateGroup(const std::string& name) const {
  const hid_t g = H5Gcreate2(id(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (g < 0) Fail("cannot create group '" + name + "'");
  return Node(Handle(g, H5Gclose), file_, path_ == "/" ? "/" + name : path_ + "/" + name);
}

Node Node::OpenGroup(const std::string& name) const {
  if (!Has(name)) Fail("missing group '" + name + "'");
  const hid_t g = H5Gopen2(id(), name.c_str(), H5P_DEFAULT);
  if (g < 0) Fail("'" + name + "' is not a group");
  return Node(Handle(g, H5Gclose), file_, path_ == "/" ? "/" + name : path_ + "/" + name);
}

bool Node::Has(const std::string& name) const { return H5Lexists(id(), name.c_str(), H5P_DEFAULT) > 0; }

std::vector<std::string> Node::Children() const {
  std::vector<std::string> names;
  H5Literate(id(), H5_INDEX_NAME, H5_ITER_INC, nullptr, CollectName, &names);
  return names;
}

template <typename T>
void Node::WriteTyped(const std::string& name, const std::vector<T>& data, std::vector<hsize_t> dims,
                      hid_t type) const {
  hsize_t n = 1;
  for (hsize_t d : dims) n *= d;
  if (n != data.size()) Fail("dataset '" + name + "': shape does not match the data");
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
  Handle props(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (n > 1024) {
    std::vector<hsize_t> chunk = dims;
    // Chunks of about 64k elements along the first axis.
    hsize_t row = n / std::max<hsize_t>(dims[0], 1);
    chunk[0] = std::max<hsize_t>(1, std::min<hsize_t>(dims[0], 65536 / std::max<hsize_t>(row, 1)));
    H5Pset_chunk(props.get(), static_cast<int>(dims.size()), chunk.data());
    H5Pset_shuffle(props.get());
    H5Pset_deflate(props.get(), 4);
  }
  Handle set(H5Dcreate2(id(), name.c_str(), type, space.get(), H5P_DEFAULT, props.get(), H5P_DEFAULT), H5Dclose);
  if (!set.valid()) Fail("cannot create dataset '" + name + "'");
  if (n > 0 && H5Dwrite(set.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0) {
    Fail("cannot write dataset '" + name + "'");
  }
}

void Node::Write(const std::string& name, const std::vector<double>& data, std::vector<hsize_t> dims) const {
  WriteTyped(name, data, std::move(dims), H5T_NATIVE_DOUBLE);
}
void Node::Write(const std::string& name, const std::vector<std::int64_t>& data, std::vector<hsize_t> dims) const {
  WriteTyped(name, data, std::move(dims), H5T_NATIVE_INT64);
}
void Node::Write(const std::string& name, const std::vector<std::uint8_t>& data, std::vector<hsize_t> dims) const {
  WriteTyped(name, data, std::move(dims), H5T_NATIVE_UINT8);
}

template <typename T>
std::vector<T> Node::ReadTyped(const std::string& name, std::vector<hsize_t>* dims, hid_t type) const {
  if (!Has(name)) Fail("missing dataset '" + name + "'");
  Handle set(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!set.valid()) Fail("'" + name + "' is not a dataset");
  Handle space(H5Dget_space(set.get()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  std::vector<hsize_t> shape(std::max(rank, 0));
  H5Sget_simple_extent_dims(space.get(), shape.data(), nullptr);
  hsize_t n = 1;
  for (hsize_t d : shape) n *= d;
  std::vector<T> out(n);
  if (n > 0 && H5Dread(set.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0) {
    Fail("cannot read dataset '" + name + "' as numbers");
  }
  if (dims) *dims = shape;
  return out;
}

std::vector<double> Node::ReadDoubles(const std::string& name, std::vector<hsize_t>* dims) const {
  return ReadTyped<double>(name, dims, H5T_NATIVE_DOUBLE);
}
std::vector<std::int64_t> Node::ReadInts(const std::string& name, std::vector<hsize_t>* dims) const {
  return ReadTyped<std::int64_t>(name, dims, H5T_NATIVE_INT64);
}

void Node::WriteString(const std::string& name, const std::string& text) const {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), std::max<size_t>(1, text.size()));
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle set(H5Dcreate2(id(), name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
  if (!set.valid()) Fail("cannot create dataset '" + name + "'");
  const std::string padded = text.empty() ? std::string(1, '\0') : text;
  if (H5Dwrite(set.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, padded.data()) < 0) {
    Fail("cannot write dataset '" + name + "'");
  }
}

std::string Node::ReadString(const std::string& name) const {
  if (!Has(name)) Fail("missing dataset '" + name + "'");
  Handle set(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!set.valid()) Fail("'" + name + "' is not a dataset");
  Handle type(H5Dget_type(set.get()), H5Tclose);
  Handle space(H5Dget_space(set.get()), H5Sclose);
  if (H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) > 0 ||
      H5Sget_simple_extent_type(space.get()) != H5S_SCALAR) {
    Fail("dataset '" + name + "' is not a scalar fixed-length string");
  }
  std::string s(H5Tget_size(type.get()), '\0');
  if (H5Dread(set.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, s.data()) < 0) Fail("cannot read dataset '" + name + "'");
  while (!s.empty() && s.back() == '\0') s.pop_back();
  return s;
}

void Node::CreateExtendable(const std::string& name, hid_t type, hsize_t chunk) const {
  const hsize_t zero = 0, unlimited = H5S_UNLIMITED;
  Handle space(H5Screate_simple(1, &zero, &unlimited), H5Sclose);
  Handle props(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  H5Pset_chunk(props.get(), 1, &chunk);
  H5Pset_shuffle(props.get());
  H5Pset_deflate(props.get(), 4);
  Handle set(H5Dcreate2(id(), name.c_str(), type, space.get(), H5P_DEFAULT, props.get(), H5P_DEFAULT), H5Dclose);
  if (!set.valid()) Fail("cannot create dataset '" + name + "'");
}

hsize_t Node::Length(const std::string& name) const {
  if (!Has(name)) Fail("missing dataset '" + name + "'");
  Handle set(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose);
  Handle space(H5Dget_space(set.get()), H5Sclose);
  if (H5Sget_simple_extent_ndims(space.get()) != 1) Fail("dataset '" + name + "' is not 1-D");
  hsize_t n = 0;
  H5Sget_simple_extent_dims(space.get(), &n, nullptr);
  return n;
}

void Node::Truncate(const std::string& name, hsize_t length) const {
  Handle set(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!set.valid() || H5Dset_extent(set.get(), &length) < 0) Fail("cannot resize dataset '" + name + "'");
}

template <typename T>
void Node::AppendTyped(const std::string& name, const std::vector<T>& data, hid_t type) const {
  const hsize_t old = Length(name), add = data.size(), total = old + add;
  Handle set(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (H5Dset_extent(set.get(), &total) < 0) Fail("cannot extend dataset '" + name + "'");
  if (add == 0) return;
  Handle file_space(H5Dget_space(set.get()), H5Sclose);
  H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, &old, nullptr, &add, nullptr);
  Handle mem_space(H5Screate_simple(1, &add, nullptr), H5Sclose);
  if (H5Dwrite(set.get(), type, mem_space.get(), file_space.get(), H5P_DEFAULT, data.data()) < 0) {
    Fail("cannot append to dataset '" + name + "'");
  }
}

void Node::Append(const std::string& name, const std::vector<double>& data) const {
  AppendTyped(name, data, H5T_NATIVE_DOUBLE);
}
void Node::Append(const std::string& name, const std::vector<std::int64_t>& data) const {
  AppendTyped(name, data, H5T_NATIVE_INT64);
}
void Node::Append(const std::string& name, const std::vector<std::uint8_t>& data) const {
  AppendTyped(name, data, H5T_NATIVE_UINT8);
}

void Node::SetAttr(const std::string& name, const std::string& value) const {
  if (HasAttr(name)) H5Adelete(id(), name.c_str());
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), std::max<size_t>(1, value.size()));
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attr(H5Acreate2(id(), name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  const std::string padded = value.empty() ? std::string(1, '\0') : value;
  if (!attr.valid() || H5Awrite(attr.get(), type.get(), padded.data()) < 0) Fail("cannot write attribute '" + name + "'");
}

void Node::SetAttr(const std::string& name, double value) const {
  if (HasAttr(name)) H5Adelete(id(), name.c_str());
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attr(H5Acreate2(id(), name.c_str(), H5T_NATIVE_DOUBLE, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!attr.valid() || H5Awrite(attr.get(), H5T_NATIVE_DOUBLE, &value) < 0) Fail("cannot write attribute '" + name + "'");
}

void Node::SetAttr(const std::string& name, std::int64_t value) const {
  if (HasAttr(name)) H5Adelete(id(), name.c_str());
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attr(H5Acreate2(id(), name.c_str(), H5T_NATIVE_INT64, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!attr.valid() || H5Awrite(attr.get(), H5T_NATIVE_INT64, &value) < 0) Fail("cannot write attribute '" + name + "'");
}

bool Node::HasAttr(const std::string& name) const { return H5Aexists(id(), name.c_str()) > 0; }

void Node::RemoveAttr(const std::string& name) const {
  if (H5Adelete(id(), name.c_str()) < 0) Fail("cannot remove attribute '" + name + "'");
}

void Node::Remove(const std::string& name) const {
  if (H5Ldelete(id(), name.c_str(), H5P_DEFAULT) < 0) Fail("cannot remove '" + name + "'");
}

std::string Node::StringAttr(const std::string& name) const {
  if (!HasAttr(name)) Fail("missing attribute '" + name + "'");
  Handle attr(H5Aopen(id(), name.c_str(), H5P_DEFAULT), H5Aclose);
  Handle type(H5Aget_type(attr.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) > 0) {
    Fail("attribute '" + name + "' is not a fixed-length string");
  }
  std::string s(H5Tget_size(type.get()), '\0');
  if (H5Aread(attr.get(), type.get(), s.data()) < 0) Fail("cannot read attribute '" + name + "'");
  while (!s.empty() && s.back() == '\0') s.pop_back();
  return s;
}

double Node::DoubleAttr(const std::string& name) const {
  if (!HasAttr(name)) Fail("missing attribute '" + name + "'");
  Handle attr(H5Aopen(id(), name.c_str(), H5P_DEFAULT), H5Aclose);
  double v = 0;
  if (H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &v) < 0) Fail("attribute '" + name + "' is not a number");
  return v;
}

std::int64_t Node::IntAttr(const std::string& name) const {
  if (!HasAttr(name)) Fail("missing attribute '" + name + "'");
  Handle attr(H5Aopen(id(), name.c_str(), H5P_DEFAULT), H5Aclose);
  std::int64_t v = 0;
  if (H5Aread(attr.get(), H5T_NATIVE_INT64, &v) < 0) Fail("attribute '" + name + "' is not an integer");
  return v;
}

Node CreateFile(const std::string& path) {
  Quiet();
  const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0) throw std::runtime_error(path + ": cannot create HDF5 file");
  return Node(Handle(f, H5Fclose), path, "/");
}

Node OpenFile(const std::string& path, bool writable) {
  Quiet();
  if (H5Fis_hdf5(path.c_str()) <= 0) {
    FILE* probe = std::fopen(path.c_str(), "rb");
    if (!probe) throw std::runtime_error(path + ": cannot open file");
    std::fclose(probe);
    throw std::runtime_error(path + ": not an HDF5 file");
  }
  const hid_t f = H5Fopen(path.c_str(), writable ? H5F_ACC_RDWR : H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw std::runtime_error(path + ": cannot open HDF5 file");
  return Node(Handle(f, H5Fclose), path, "/");
}

}  // namespace rcap::h5
