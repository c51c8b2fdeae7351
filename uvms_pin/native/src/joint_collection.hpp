// The joint types of the compiled core's model: the nine it supports (core.hpp,
// build_model; uvms_pin/native/__init__.py, JOINT_CODES), as a Pinocchio joint
// collection, and the mimic joint, which Pinocchio's model and data code names (the
// core never builds one). Pinocchio's default collection has 25 types, and every visitor
// of the recursions and every integrate / dIntegrate is compiled for each type of the
// model's joint variant: with these ten, the core compiles in a fraction of the time.
#pragma once

#include <boost/variant.hpp>
#include <pinocchio/multibody/joint/joint-collection.hpp>

namespace uvms {

template <typename _Scalar, int _Options>
struct JointCollectionTpl {
  typedef _Scalar Scalar;
  static constexpr int Options = _Options;

  typedef pinocchio::JointModelRevoluteTpl<Scalar, Options, 0> JointModelRX;
  typedef pinocchio::JointModelRevoluteTpl<Scalar, Options, 1> JointModelRY;
  typedef pinocchio::JointModelRevoluteTpl<Scalar, Options, 2> JointModelRZ;
  typedef pinocchio::JointModelRevoluteUnalignedTpl<Scalar, Options> JointModelRevoluteUnaligned;
  typedef pinocchio::JointModelPrismaticTpl<Scalar, Options, 0> JointModelPX;
  typedef pinocchio::JointModelPrismaticTpl<Scalar, Options, 1> JointModelPY;
  typedef pinocchio::JointModelPrismaticTpl<Scalar, Options, 2> JointModelPZ;
  typedef pinocchio::JointModelPrismaticUnalignedTpl<Scalar, Options> JointModelPrismaticUnaligned;
  typedef pinocchio::JointModelFreeFlyerTpl<Scalar, Options> JointModelFreeFlyer;
  typedef pinocchio::JointModelCompositeTpl<Scalar, Options, JointCollectionTpl> JointModelComposite;
  typedef pinocchio::JointModelMimicTpl<Scalar, Options, JointCollectionTpl> JointModelMimic;

  typedef boost::variant<JointModelRX, JointModelRY, JointModelRZ, JointModelFreeFlyer,
                         JointModelRevoluteUnaligned, JointModelPX, JointModelPY, JointModelPZ,
                         JointModelPrismaticUnaligned, boost::recursive_wrapper<JointModelMimic>>
      JointModelVariant;

  typedef pinocchio::JointDataRevoluteTpl<Scalar, Options, 0> JointDataRX;
  typedef pinocchio::JointDataRevoluteTpl<Scalar, Options, 1> JointDataRY;
  typedef pinocchio::JointDataRevoluteTpl<Scalar, Options, 2> JointDataRZ;
  typedef pinocchio::JointDataRevoluteUnalignedTpl<Scalar, Options> JointDataRevoluteUnaligned;
  typedef pinocchio::JointDataPrismaticTpl<Scalar, Options, 0> JointDataPX;
  typedef pinocchio::JointDataPrismaticTpl<Scalar, Options, 1> JointDataPY;
  typedef pinocchio::JointDataPrismaticTpl<Scalar, Options, 2> JointDataPZ;
  typedef pinocchio::JointDataPrismaticUnalignedTpl<Scalar, Options> JointDataPrismaticUnaligned;
  typedef pinocchio::JointDataFreeFlyerTpl<Scalar, Options> JointDataFreeFlyer;
  typedef pinocchio::JointDataCompositeTpl<Scalar, Options, JointCollectionTpl> JointDataComposite;
  typedef pinocchio::JointDataMimicTpl<Scalar, Options, JointCollectionTpl> JointDataMimic;

  typedef boost::variant<JointDataRX, JointDataRY, JointDataRZ, JointDataFreeFlyer,
                         JointDataRevoluteUnaligned, JointDataPX, JointDataPY, JointDataPZ,
                         JointDataPrismaticUnaligned, boost::recursive_wrapper<JointDataMimic>>
      JointDataVariant;
};

// The core's model and data types.
template <typename Scalar>
using ModelT = pinocchio::ModelTpl<Scalar, 0, JointCollectionTpl>;
template <typename Scalar>
using DataT = pinocchio::DataTpl<Scalar, 0, JointCollectionTpl>;
using Model = ModelT<double>;
using Data = DataT<double>;

}  // namespace uvms
